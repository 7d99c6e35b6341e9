//! The flow regime of a pan: its Froude number and the regime of the bed
//! it implies (Mellmann 2001), and the warning for a pan outside the
//! study's rolling/cascading regime. A leaf: the study warns with it, the
//! design writes the Froude number, the report shows the warning.

use pancoat_trajectory::PanRecord;

/// The Froude number omega^2 R / g of a pan (Section 3.1: 0.016 at 20 rpm
/// and R = 35.8 mm).
pub fn froude_number(pan: &PanRecord) -> f64 {
    let omega = pan.speed_rpm * std::f64::consts::TAU / 60.0;
    omega * omega * pan.radius_m / 9.81
}

/// The bed's regime for a Froude number, from Mellmann (2001): slumping
/// below 1e-4, rolling and cascading up to 0.1 (the study's, Section 4.3),
/// cataracting up to 1, centrifuging above.
pub fn flow_regime(froude: f64) -> &'static str {
    match froude {
        f if f < 1e-4 => "slumping",
        f if f <= 0.1 => "rolling/cascading",
        f if f < 1.0 => "cataracting",
        _ => "centrifuging",
    }
}

/// A warning when the pan runs outside the study's rolling/cascading
/// regime, where its spray zone, bed surface and results do not apply.
pub fn flow_regime_warning(pan: &PanRecord) -> Option<String> {
    let froude = froude_number(pan);
    let regime = flow_regime(froude);
    (regime != "rolling/cascading").then(|| {
        format!(
            "warning: the pan's Froude number omega^2 R / g is {froude:.3} ({} rpm, radius {:.1} mm): the bed is {regime} (Mellmann 2001), outside the rolling/cascading regime (1e-4 to 0.1) of the study (0.016); the free surface the spray sees and the study's results do not apply there (`pan.speed_rpm`, `pan.radius_mm`)",
            pan.speed_rpm,
            pan.radius_m * 1e3
        )
    })
}
