//! Controllers, observers and filters as plain state machines (no simulator access). The
//! code itself is the no_std crate `glidefish-control`, the one that runs on the robot; these
//! are its modules under their old paths, plus what needs std or the model: frequency
//! responses and poles ([`response`]), the yaw's Lie derivatives for the equivalent-control
//! heading law (7.17) by AD ([`yaw_lie`]), and the reports' controller descriptions
//! ([`description`]).
pub use glidefish_control::{autopilot, filters, glide, heading, observer, passivity, pid, real};

pub mod response;
pub mod run;
pub mod yaw_lie;

use glidefish_control::glide::GlideController;

/// A controller's name with its settings (e.g. "P (K_p = 0.5)"), as the reports print it.
pub fn description<C: GlideController + ?Sized>(controller: &C) -> String {
    let mut s = String::new();
    // writing into a String cannot fail
    let _ = controller.describe(&mut s);
    s
}
