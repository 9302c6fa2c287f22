//! Uses every part of glidefish-control from a `#![no_std]` library with its own panic
//! handler (see Cargo.toml).
#![no_std]

use glidefish_control::filters::{Butterworth2, FirstOrderLowPass};
use glidefish_control::glide::{GlideController, GlideMeasurement, SmoothLaw};
use glidefish_control::heading::{GainLaw, HeadingAutopilot, HeadingSettings};
use glidefish_control::observer::{ObserverModel, OutputObserver};
use glidefish_control::passivity::PassivityDesign;
use glidefish_control::pid::{PiController, PiGains};
use glidefish_control::{Autopilot, Readings};

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

struct Decay;
impl ObserverModel<1> for Decay {
    fn field(&self, x: &[f64; 1], u: f64) -> [f64; 1] {
        [-x[0] + u]
    }
    fn output(&self, x: &[f64; 1]) -> f64 {
        x[0]
    }
}

/// One tick of everything, as a firmware's timer interrupt would call it; returns the sum of
/// the outputs (NaN if a constructor failed).
#[no_mangle]
pub extern "C" fn glidefish_control_tick(t: f64, yaw: f64, pitch: f64) -> f64 {
    let r = Readings { attitude: [0.0, pitch, yaw], rates: [0.0, 0.01, -0.02], depth: 1.0, velocity: Some([0.27, 0.0, 0.02]), position: None };
    let mut sum = 0.0;
    let Ok(mut heading) = HeadingAutopilot::new(HeadingSettings::default()) else { return f64::NAN };
    sum += heading.step(t, &r).tail.unwrap_or(0.0);
    let full = HeadingSettings { gain: GainLaw::FullState { equilibrium: [0.0; 9] }, ..HeadingSettings::default() };
    let Ok(mut heading) = HeadingAutopilot::new(full) else { return f64::NAN };
    sum += heading.step(t, &r).tail.unwrap_or(0.0);
    let (Ok(mut bw), Ok(mut lp)) = (Butterworth2::new(50.0, 10.0), FirstOrderLowPass::new(0.8)) else { return f64::NAN };
    sum += bw.step(pitch) + lp.step(yaw);
    let Ok(mut pi) = PiController::new(PiGains::default_pi(), -0.5) else { return f64::NAN };
    sum += pi.update(&GlideMeasurement { speed: 0.24, glide_angle: pitch }, t);
    let Ok(design) = PassivityDesign::new(2.0, 2.95, 0.5, 0.24, -0.5, 0.05) else { return f64::NAN };
    sum += SmoothLaw::command(&design, 0.24, pitch);
    let Ok(mut obs) = OutputObserver::new(Decay, [3.0], [0.0], 1e-3) else { return f64::NAN };
    let _ = obs.update(0.0, yaw, 0.0);
    if let Ok(x) = obs.update(t.abs(), yaw, 0.0) {
        sum += x[0];
    }
    // the name without allocating
    sum += pi.name().len() as f64;
    sum
}
