//! The coating analysis of the study (Sections 2 and 3.2): pure functions,
//! each citing the equation it implements.

/// Area-weighted mean thickness over a set of areas, Eq. 8:
/// mu = (1/S) sum_i mu_i S_i with S = sum_i S_i. `NaN` for zero area.
pub fn mean_thickness(thickness_m: &[f64], areas_m2: &[f64]) -> f64 {
    let total: f64 = areas_m2.iter().sum();
    let weighted: f64 = thickness_m.iter().zip(areas_m2).map(|(h, a)| h * a).sum();
    weighted / total
}

/// The area-weighted relative standard deviation of the thickness over a
/// tablet, Eq. 9: sigma = (1/mu) sqrt(sum_i S_i (mu_i - mu)^2 / S), with mu
/// from Eq. 8. `NaN` when the mean is zero.
pub fn relative_standard_deviation(thickness_m: &[f64], areas_m2: &[f64]) -> f64 {
    let mean = mean_thickness(thickness_m, areas_m2);
    let total: f64 = areas_m2.iter().sum();
    let spread: f64 = thickness_m
        .iter()
        .zip(areas_m2)
        .map(|(h, a)| a * (h - mean).powi(2))
        .sum();
    (spread / total).sqrt() / mean
}

/// The average tablet, Eq. 19: h_j = (1/N) sum_i h_ij, the mean over the
/// `tablets` (each a thickness per triangle, all of one shape) of triangle j.
pub fn average_tablet<'a>(tablets: impl IntoIterator<Item = &'a [f64]>) -> Vec<f64> {
    let mut sum: Vec<f64> = Vec::new();
    let mut count = 0usize;
    for thickness in tablets {
        if sum.is_empty() {
            sum = vec![0.0; thickness.len()];
        }
        for (s, h) in sum.iter_mut().zip(thickness) {
            *s += h;
        }
        count += 1;
    }
    sum.iter().map(|s| s / count as f64).collect()
}

/// Mean thickness on the cap and on the band of a tablet, Eqs. 20 and 21:
/// mu_c = sum_j h_j^c A_j^c / sum_j A_j^c, and likewise mu_b.
pub fn cap_band_means(thickness_m: &[f64], areas_m2: &[f64], is_cap: &[bool]) -> (f64, f64) {
    let mut sums = [0.0f64; 4];
    for ((h, a), &cap) in thickness_m.iter().zip(areas_m2).zip(is_cap) {
        let k = if cap { 0 } else { 2 };
        sums[k] += h * a;
        sums[k + 1] += a;
    }
    (sums[0] / sums[1], sums[2] / sums[3])
}

/// The cap-to-band coating thickness ratio mu_c / mu_b (Eq. 4's left side).
pub fn thickness_ratio(cap_mean_m: f64, band_mean_m: f64) -> f64 {
    cap_mean_m / band_mean_m
}

/// The cap-to-band projected area ratio alpha = S'_c / S'_b from the
/// thickness ratio and beta, by Eq. 4: alpha = (mu_c / mu_b) beta.
pub fn projected_area_ratio(thickness_ratio: f64, beta: f64) -> f64 {
    thickness_ratio * beta
}

/// The cap-to-band sample ratio m_c / m_b of the ray sampler (Eq. 6, which
/// it estimates S'_c / S'_b by): ray hits on the cap over hits on the band.
pub fn sample_ratio(cap_hits: u64, band_hits: u64) -> f64 {
    cap_hits as f64 / band_hits as f64
}

/// The normalised sample ratio, Eq. 7: (m_c / m_b) / beta, which should
/// equal the thickness ratio mu_c / mu_b.
pub fn normalised_sample_ratio(sample_ratio: f64, beta: f64) -> f64 {
    sample_ratio / beta
}

/// The cap-to-band RSD of Eq. 12, for uniform coats on the cap and on the
/// band with projected area ratio `alpha` (Eq. 10) and surface area ratio
/// `beta` (Eq. 11):
/// sigma = (beta+1)/(alpha+1) sqrt([beta (alpha/beta - (alpha+1)/(beta+1))^2
/// + (1 - (alpha+1)/(beta+1))^2] / (beta+1)). Zero at alpha = beta.
pub fn rsd_cap_band(alpha: f64, beta: f64) -> f64 {
    let mean = (alpha + 1.0) / (beta + 1.0);
    let cap = beta * (alpha / beta - mean).powi(2);
    let band = (1.0 - mean).powi(2);
    (beta + 1.0) / (alpha + 1.0) * ((cap + band) / (beta + 1.0)).sqrt()
}

/// The coefficient of variation (population standard deviation over the
/// mean) of `values`, e.g. the coating volume of each tablet: the
/// inter-tablet variability. `NaN` for no values or a zero mean.
pub fn coefficient_of_variation(values: &[f64]) -> f64 {
    let count = values.len() as f64;
    let mean = values.iter().sum::<f64>() / count;
    let variance = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / count;
    variance.sqrt() / mean
}

/// The visits of a tablet to the spray zone: each run of consecutive frames
/// in which it received coating (Section 1's "coating trial"), as
/// (first frame, number of frames).
pub fn visits(in_zone: &[bool]) -> Vec<(usize, usize)> {
    let mut runs = Vec::new();
    let mut start = None;
    for (frame, &inside) in in_zone.iter().enumerate() {
        match (inside, start) {
            (true, None) => start = Some(frame),
            (false, Some(first)) => {
                runs.push((first, frame - first));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(first) = start {
        runs.push((first, in_zone.len() - first));
    }
    runs
}

/// Thickness increment of Eq. 18: h = n V_p dt / A for `pixels` pixels of
/// spray rate `volume_rate_per_pixel_m3_s` over `dt_s` on a triangle of `area_m2`.
pub fn thickness_increment(
    pixels: u64,
    volume_rate_per_pixel_m3_s: f64,
    dt_s: f64,
    area_m2: f64,
) -> f64 {
    pixels as f64 * volume_rate_per_pixel_m3_s * dt_s / area_m2
}
