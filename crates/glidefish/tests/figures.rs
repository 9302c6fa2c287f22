//! The figure list of `glidefish::figures`: cheap figures computed through the list, their
//! caption statistics checked against their typed rows.

use glidefish::ensemble::runner::{NoProgress, Progress};
use glidefish::figures::{spec, CommandContext, FigureData, Kind, Resolution, FIGURES};

#[test]
fn the_list_names_every_figure_once_with_its_files() {
    let mut ids: Vec<&str> = FIGURES.iter().map(|f| f.id).collect();
    ids.dedup();
    assert_eq!(ids.len(), FIGURES.len());
    for f in FIGURES {
        assert!(!f.stems.is_empty() && f.stems.iter().all(|s| s.starts_with("fig_")), "{}", f.id);
        assert!(f.title.contains(&f.id[..3]), "{}: {}", f.id, f.title);
    }
    assert_eq!(spec("5.5").unwrap().kind, Kind::Sweep);
    assert!(spec("5.4").is_none());
}

#[test]
fn fig_5_5_caption_is_computed_from_its_sweep_rows() {
    let s = spec("5.5").unwrap();
    let cmd = s.command(&CommandContext { dir: std::path::Path::new("figs"), resolution: Resolution::Quick, reference_flag: "" });
    assert_eq!(
        cmd,
        "glidefish sweep spiral --vehicle miniature-glider --m0 30g --rp1 0.5cm --tail 30deg..60deg:4 --format csv --out figs/fig_5_5_radius_vs_tail.csv --plot figs/fig_5_5_radius_vs_tail.svg --x tail_deg --y R_m"
    );
    let fig = s.compute(Resolution::Quick, &mut NoProgress).unwrap();
    let FigureData::Sweep(sw) = &fig.data else { panic!("not a sweep: {:?}", fig.data) };
    let recs: Vec<_> = sw.points.iter().map(|p| p.outcome.as_ref().unwrap()).collect();
    assert_eq!(recs.len(), 4);
    let tails: Vec<f64> = recs.iter().map(|r| r.tail_deg).collect();
    assert!((tails[0] - 30.0).abs() < 1e-9 && (tails[3] - 60.0).abs() < 1e-9, "{tails:?}");
    let r: Vec<f64> = recs.iter().map(|r| r.radius_m).collect();
    let mono = if r.windows(2).all(|w| w[1] < w[0]) { "falling throughout" } else if r.windows(2).all(|w| w[1] > w[0]) { "rising throughout" } else { "not monotonic" };
    let want = format!("as δ goes from 30° to 60°, R from {:.3} m to {:.3} m ({mono}).", r[0], r[3]);
    assert!(fig.caption.ends_with(&want), "{}\nwant …{want}", fig.caption);
    // Table 5.2: a larger tail angle turns tighter
    assert_eq!(mono, "falling throughout");
    assert_eq!(fig.notes.len(), 1);
}

#[test]
fn fig_6_2_caption_holds_the_runs_settling_times() {
    let fig = spec("6.2").unwrap().compute(Resolution::Quick, &mut NoProgress).unwrap();
    let FigureData::Sagittal(st) = &fig.data else { panic!("not a sagittal run") };
    let m = st.records();
    assert_eq!(m.len(), 2);
    let t = |i: usize| format!("{:.2} s", m[i].settling_time_s.expect("both runs settle"));
    assert!(fig.caption.contains(&format!("the open loop settles to θ_ge within 2 % of the initial error in {}, passivity control (6.30) with K_C = 2 in {} (peak |u_δ| {:.2}°)", t(0), t(1), m[1].peak_command_deg)), "{}", fig.caption);
    assert!((st.params.k_fd - 2.95).abs() < 1e-12);
    // passivity control settles faster than the open loop
    assert!(m[1].settling_time_s < m[0].settling_time_s);
}

#[derive(Default)]
struct Count {
    total: u64,
    done: u64,
    finished: bool,
}

impl Progress for Count {
    fn started(&mut self, total: u64) {
        self.total = total;
    }
    fn advanced(&mut self, done: u64) {
        self.done = done;
    }
    fn finished(&mut self) {
        self.finished = true;
    }
}

#[test]
fn fig_5_3_reports_progress_and_its_caption_counts_the_rows() {
    let mut p = Count::default();
    let fig = spec("5.3").unwrap().compute(Resolution::Quick, &mut p).unwrap();
    assert_eq!((p.total, p.done, p.finished), (27, 27, true));
    let FigureData::Basin(b) = &fig.data else { panic!("not a basin map") };
    assert_eq!(b.rows.len(), 27);
    let converged = b.rows.iter().filter(|r| r.converged == 1).count();
    assert_eq!(converged, b.summary.converged);
    assert!(converged > 0);
    let pct = 100.0 * converged as f64 / 27.0;
    assert!(fig.caption.contains(&format!("{pct:.1} % of the 27 starts converge within 200 s")), "{}", fig.caption);
    let mut times: Vec<f64> = b.rows.iter().map(|r| r.time_s).filter(|t| t.is_finite()).collect();
    let med = glidefish::figures::median(&mut times);
    assert!(fig.caption.contains(&format!("(median {med:.1} s)")), "{}", fig.caption);
    assert!(fig.caption.contains(&format!("in {:.1}–{:.1} s", times[0], times[times.len() - 1])), "{}", fig.caption);
}
