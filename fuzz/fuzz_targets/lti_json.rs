//! `lti care` problems (`lti::problem::CareProblem::from_json`), and every small problem
//! that parses solved with `CareProblem::solve` (`lti::care` / `care_filter`): an error or a
//! solution with finite P, gain and closed-loop eigenvalues, never a panic or a hang.
#![no_main]

use glidefish::lti::problem::CareProblem;
use libfuzzer_sys::fuzz_target;

/// Largest dimension solved: the solvers are O(n³) and the fuzzer wants many runs a second.
const MAX_N: usize = 8;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(p) = CareProblem::from_json(text) else { return };
    let small = [&p.a, &p.b, &p.q, &p.r].into_iter().chain(p.s.as_ref()).all(|m| m.nrows() <= MAX_N && m.ncols() <= MAX_N);
    if !small {
        return;
    }
    match p.solve() {
        Ok(sol) => {
            assert!(sol.p.iter().all(|x| x.is_finite()), "P = {}", sol.p);
            assert!(sol.gain.iter().all(|x| x.is_finite()), "gain = {}", sol.gain);
            assert!(sol.eig_closed.iter().all(|z| z.re.is_finite() && z.im.is_finite()), "eig = {:?}", sol.eig_closed);
        }
        Err(e) => {
            let _ = (e.to_string(), e.is_input_error());
        }
    }
});
