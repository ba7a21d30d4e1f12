//! Asking for a number of modes finishes on the full SML viaduct and agrees with asking
//! for the modes below a frequency (a stalled residual once made the basis grow forever).

use guideway::track::StraightAlignment;
use guideway::viaduct::modal::ModeTarget;
use guideway::viaduct::{Viaduct, ViaductSpec};

#[test]
fn count_targets_match_frequency_targets_on_the_full_sml_span() {
    let spec = ViaductSpec::sml(2);
    let v = Viaduct::build(
        &spec,
        &StraightAlignment {
            length: 60.0,
            gauge: 2.24,
        },
    )
    .unwrap();
    let below = v.modes(ModeTarget::Below(40.0)).unwrap();
    assert!(below.len() >= 10, "{} modes below 40 Hz", below.len());
    for count in [1, 3, 7] {
        let m = v.modes(ModeTarget::Count(count)).unwrap();
        assert_eq!(m.len(), count);
        for i in 0..count {
            let (a, b) = (m.frequency(i), below.frequency(i));
            assert!(
                (a - b).abs() < 1e-6 * b,
                "mode {i} of {count}: {a} vs {b} Hz"
            );
        }
    }
}
