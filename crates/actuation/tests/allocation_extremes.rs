//! Current allocation never exceeds its limit, for any requested field and position: field
//! magnitudes from 1e-300 to 1e300 mT in any direction, positions anywhere within ±0.1 m
//! (far outside the rig's workspace included), any current limit. Every `Ok` allocation has
//! finite currents within the limit; anything else is an error, never a panic.

use helinav_actuation::{ActuationParams, CoilSystem};
use nalgebra::Vector3;
use proptest::prelude::*;

fn unit() -> impl Strategy<Value = Vector3<f64>> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
        .prop_filter("non-zero direction", |(x, y, z)| {
            x * x + y * y + z * z > 1e-6
        })
        .prop_map(|(x, y, z)| Vector3::new(x, y, z).normalize())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, rng_seed: proptest::test_runner::RngSeed::Fixed(13), ..ProptestConfig::default() })]

    #[test]
    fn no_request_drives_a_coil_beyond_its_limit(
        dir in unit(),
        log_b in -300.0..300.0f64,
        (x, y, z) in (-0.1..0.1f64, -0.1..0.1f64, -0.1..0.1f64),
        limit in prop_oneof![Just(5.0), 1e-3..100.0f64],
    ) {
        let params = ActuationParams { max_current_a: limit, ..ActuationParams::default() };
        let sys = CoilSystem::new(&params).unwrap();
        let b = dir * 10f64.powf(log_b);
        if let Ok(a) = sys.allocate(&Vector3::new(x, y, z), &b) {
            for (k, i) in a.currents_a.iter().enumerate() {
                prop_assert!(i.is_finite(), "coil {k}: {i}");
                prop_assert!(i.abs() <= limit * (1.0 + 1e-12), "coil {k}: {i} A > {limit} A");
            }
            prop_assert!(a.scale.is_finite() && (0.0..=1.0).contains(&a.scale), "scale {}", a.scale);
        }
    }
}
