//! Checks on a finished simulation before it is reported: a result beyond the model's
//! small-deflection range is not physical, and a failed integration is told with the
//! scenario key most likely responsible.

use flexarm_core::integrate::Status;
use flexarm_core::model::arm::ArmModel;
use flexarm_core::sim::validity::beyond_bound;
use flexarm_core::sim::SimResult;

use crate::culprit;
use crate::scenario::Loaded;

/// Marks `r` failed at the first sample whose tip deflection or twist is beyond the
/// small-deflection bound (`flexarm_core::sim::validity`), keeping the samples up to
/// that one, and adds the likely key to the reason of a failed integration.
pub fn check(r: &mut SimResult, model: &ArmModel, l: &Loaded) {
    let lengths = [model.params.link1.length, model.params.link2.length];
    let first = r
        .samples
        .iter()
        .position(|s| beyond_bound(s.w_tip, s.eta_tip, lengths).is_some());
    if let Some(k) = first {
        let s = &r.samples[k];
        let excess = beyond_bound(s.w_tip, s.eta_tip, lengths).expect("found above");
        let key = excess.key();
        let value = culprit::value_of(l, key).unwrap_or_default();
        r.status = Status::Failed {
            time: s.t,
            reason: format!(
                "{excess}: the result is not physical from here on; likely key: {key} = {value}"
            ),
        };
        r.samples.truncate(k + 1);
        r.states.truncate(k + 1);
        return;
    }
    if let Status::Failed { reason, .. } = &mut r.status {
        if let Some(why) = culprit::integration(l) {
            *reason = format!("{reason}; {why}");
        }
    }
}
