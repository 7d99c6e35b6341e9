//! The coating analysis of the study (Sections 2 and 3.2): pure functions,
//! each citing the equation it implements; beside them what a coating run
//! reports ([`results`]) and replicas taken together ([`replicas`]).

pub mod replicas;
pub mod results;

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

/// The average tablet, Eq. 19: h_j = (1/N) sum_i h_ij, from the sums over
/// the N tablets of one shape of each triangle's thickness (the coater keeps
/// these sums as it deposits, so the average costs one pass over one
/// tablet's triangles, not over every tablet's). `count` 0 gives the sums.
pub fn average_tablet(sums_m: &[f64], count: usize) -> Vec<f64> {
    sums_m.iter().map(|s| s / count.max(1) as f64).collect()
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

/// The visits of tablets to the spray zone, counted frame by frame: a visit
/// is a run of consecutive frames in which the tablet received coating
/// (Section 1's "coating trial").
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VisitTally {
    in_zone: Vec<bool>,
    visits: Vec<u32>,
    frames_in_zone: Vec<u32>,
}

impl VisitTally {
    /// A tally of `tablets` tablets, none in the zone yet.
    pub fn new(tablets: usize) -> Self {
        VisitTally {
            in_zone: vec![false; tablets],
            visits: vec![0; tablets],
            frames_in_zone: vec![0; tablets],
        }
    }

    /// The next frame: `coated` lists the tablets that received coating in
    /// it (each once). A tablet not coated in the last frame begins a visit.
    pub fn record_frame(&mut self, coated: &[usize]) {
        let mut now = vec![false; self.in_zone.len()];
        for &tablet in coated {
            now[tablet] = true;
            self.frames_in_zone[tablet] += 1;
            if !self.in_zone[tablet] {
                self.visits[tablet] += 1;
            }
        }
        self.in_zone = now;
    }

    /// Visits of `tablet` so far.
    pub fn visits(&self, tablet: usize) -> u32 {
        self.visits[tablet]
    }

    /// Frames `tablet` spent in the zone so far.
    pub fn frames_in_zone(&self, tablet: usize) -> u32 {
        self.frames_in_zone[tablet]
    }
}

/// Thickness increment of Eq. 18: h = n V_p dt / A for `pixels` pixels of
/// spray rate `volume_rate_per_pixel_m3_s` over `dt_s` on a triangle of `area_m2`.
pub fn thickness_increment(
    pixels: f64,
    volume_rate_per_pixel_m3_s: f64,
    dt_s: f64,
    area_m2: f64,
) -> f64 {
    pixels * volume_rate_per_pixel_m3_s * dt_s / area_m2
}

/// The within-region spread of a tablet's coat: the area-weighted RSD of
/// the thickness about the mean of its own region (cap or band),
/// w = (1/mu) sqrt(sum_j A_j (h_j - mu_r(j))^2 / S), with mu from Eq. 8 and
/// mu_c, mu_b from Eqs. 20-21. Eq. 9 splits exactly into the cap-to-band
/// part (Eq. 12) and this: Eq. 9^2 = Eq. 12^2 + w^2.
pub fn within_region_rsd(thickness_m: &[f64], areas_m2: &[f64], is_cap: &[bool]) -> f64 {
    within_region_covariance(thickness_m, thickness_m, areas_m2, is_cap, None).sqrt()
}

/// The within-region covariance of two coats `a` and `b` of one tablet
/// shape, relative to the squared Eq. 8 mean of `mean_of` (default the
/// mean of `(a + b) / 2`): sum_j A_j (a_j - a_r(j)) (b_j - b_r(j)) / (S mu^2),
/// with a_r and b_r the region means (Eqs. 20-21). For `a = b` it is w^2 of
/// [`within_region_rsd`].
pub fn within_region_covariance(
    a: &[f64],
    b: &[f64],
    areas_m2: &[f64],
    is_cap: &[bool],
    mean_of: Option<&[f64]>,
) -> f64 {
    let (a_cap, a_band) = cap_band_means(a, areas_m2, is_cap);
    let (b_cap, b_band) = cap_band_means(b, areas_m2, is_cap);
    let mean = match mean_of {
        Some(m) => mean_thickness(m, areas_m2),
        None => 0.5 * (mean_thickness(a, areas_m2) + mean_thickness(b, areas_m2)),
    };
    let total: f64 = areas_m2.iter().sum();
    let sum: f64 = (0..a.len())
        .map(|j| {
            let (ra, rb) = if is_cap[j] {
                (a_cap, b_cap)
            } else {
                (a_band, b_band)
            };
            areas_m2[j] * (a[j] - ra) * (b[j] - rb)
        })
        .sum();
    sum / total / (mean * mean)
}

/// The within-region spread of the average tablet split into sampling
/// noise and a real pattern, from the average tablets of two disjoint
/// halves of the tablets (e.g. even and odd ids), `even` and `odd`, whose
/// mean is the whole average tablet. With `h = (even + odd)/2` and
/// `d = (even - odd)/2`, noise that is independent between the halves gives
/// `w^2(h) = pattern + noise` and `w^2(d) = noise` in expectation, so the
/// pattern is their difference, the within-region covariance of the halves.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WithinRegionSplit {
    /// w of the whole average tablet.
    pub within: f64,
    /// The noise part, sqrt(w^2(d)).
    pub noise: f64,
    /// The pattern part, w^2(h) - w^2(d) (a variance; may come out below 0
    /// when the pattern is weaker than the noise's own scatter).
    pub pattern_variance: f64,
}

impl WithinRegionSplit {
    /// Splits the within-region spread of `(even + odd) / 2`.
    pub fn of_halves(even: &[f64], odd: &[f64], areas_m2: &[f64], is_cap: &[bool]) -> Self {
        let whole: Vec<f64> = even.iter().zip(odd).map(|(e, o)| 0.5 * (e + o)).collect();
        let half_difference: Vec<f64> = even.iter().zip(odd).map(|(e, o)| 0.5 * (e - o)).collect();
        let within_variance =
            within_region_covariance(&whole, &whole, areas_m2, is_cap, Some(&whole));
        let noise_variance = within_region_covariance(
            &half_difference,
            &half_difference,
            areas_m2,
            is_cap,
            Some(&whole),
        );
        WithinRegionSplit {
            within: within_variance.sqrt(),
            noise: noise_variance.sqrt(),
            pattern_variance: within_variance - noise_variance,
        }
    }

    /// Eq. 9 with the noise taken out: sqrt(Eq. 12^2 + pattern), the value
    /// the average tablet's RSD tends to as the run grows (the noise falls
    /// as one over the square root of the run time).
    pub fn noise_free_rsd(&self, rsd_cap_band: f64) -> f64 {
        (rsd_cap_band * rsd_cap_band + self.pattern_variance.max(0.0)).sqrt()
    }
}

/// The standard error of a mean by batch means: the sample standard
/// deviation of the per-block estimates over sqrt(number of blocks).
/// `NaN` for fewer than two finite estimates.
pub fn batch_means_stderr(estimates: &[f64]) -> f64 {
    let finite: Vec<f64> = estimates
        .iter()
        .copied()
        .filter(|e| e.is_finite())
        .collect();
    if finite.len() < 2 {
        return f64::NAN;
    }
    let k = finite.len() as f64;
    let mean = finite.iter().sum::<f64>() / k;
    let variance = finite.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (k - 1.0);
    (variance / k).sqrt()
}

/// The standard error of a ratio of counts, `(sum top / sum bottom) /
/// scale`, by batch means over `blocks` consecutive blocks of frames (the
/// thickness ratio from cap and band pixels with `scale = beta`, Eqs. 2-4;
/// a normalised sample ratio from cap and band ray hits, Eq. 7). `NaN` with
/// fewer frames than blocks or fewer than two blocks.
pub fn block_ratio_stderr(top: &[u64], bottom: &[u64], scale: f64, blocks: usize) -> f64 {
    let n = top.len().min(bottom.len());
    if blocks < 2 || n < blocks {
        return f64::NAN;
    }
    let ratios: Vec<f64> = (0..blocks)
        .map(|b| {
            let (lo, hi) = (b * n / blocks, (b + 1) * n / blocks);
            let t: u64 = top[lo..hi].iter().sum();
            let d: u64 = bottom[lo..hi].iter().sum();
            if d > 0 {
                t as f64 / d as f64 / scale
            } else {
                f64::NAN
            }
        })
        .collect();
    batch_means_stderr(&ratios)
}

/// The standard error of Eq. 12 propagated from that of alpha:
/// |d sigma / d alpha| times `alpha_stderr` (central difference).
pub fn rsd_cap_band_stderr(alpha: f64, beta: f64, alpha_stderr: f64) -> f64 {
    let step = 1e-6 * alpha.abs().max(1e-3);
    let slope =
        (rsd_cap_band(alpha + step, beta) - rsd_cap_band(alpha - step, beta)) / (2.0 * step);
    slope.abs() * alpha_stderr
}

/// The alpha on one side of alpha = beta at which Eq. 12 equals `level`
/// (`above`: alpha > beta), found by bisection between 0.3 and 6 (the RSD
/// grows monotonically away from the diagonal); `None` when the level is
/// not reached there or the alpha falls outside 0.5..=2.6 (the range of the
/// study's Fig. 1). Draws the iso-RSD contours of Fig. 1.
pub fn alpha_at_rsd(beta: f64, level: f64, above: bool) -> Option<f64> {
    let (mut lo, mut hi) = if above { (beta, 6.0) } else { (0.3, beta) };
    let f = |a: f64| rsd_cap_band(a, beta) - level;
    if f(if above { hi } else { lo }) < 0.0 {
        return None;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        let inside = f(mid) < 0.0;
        if inside == above {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let a = 0.5 * (lo + hi);
    (0.5..=2.6).contains(&a).then_some(a)
}

/// A power law `y = a t^b`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PowerLaw {
    /// Prefactor a.
    pub prefactor: f64,
    /// Exponent b (about -0.5 for the inter-tablet CoV of random coating
    /// trials).
    pub exponent: f64,
}

/// Fits `y = a t^b` to the points with positive, finite t and y (least
/// squares on the logarithms); `None` with fewer than three such points or
/// a single t.
pub fn fit_power_law(points: &[(f64, f64)]) -> Option<PowerLaw> {
    let logs: Vec<(f64, f64)> = points
        .iter()
        .filter(|(t, y)| *t > 0.0 && *y > 0.0 && t.is_finite() && y.is_finite())
        .map(|(t, y)| (t.ln(), y.ln()))
        .collect();
    if logs.len() < 3 {
        return None;
    }
    let n = logs.len() as f64;
    let (sx, sy) = logs
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let sxx: f64 = logs.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    let sxy: f64 = logs.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let exponent = sxy / sxx;
    Some(PowerLaw {
        prefactor: (my - exponent * mx).exp(),
        exponent,
    })
}

/// One sampled value of a ratio: at `x` (a spray angle), the ratio and its
/// standard error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RatioPoint {
    /// Where it was sampled.
    pub x: f64,
    /// The ratio (mu_c / mu_b).
    pub ratio: f64,
    /// Its standard error.
    pub stderr: f64,
}

/// Where a sampled ratio crosses 1, and the standard uncertainty of that x.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitCrossing {
    /// The interpolated x.
    pub x: f64,
    /// Its standard uncertainty, from the two neighbours' standard errors.
    pub x_stderr: f64,
}

/// Every crossing of `ratio = 1` between neighbouring points (sorted by x),
/// by linear interpolation; the uncertainty is the interpolated ratio's
/// standard error, sqrt((1-t)^2 s_a^2 + t^2 s_b^2), over the slope. A point
/// exactly at 1 is counted once, by the interval it ends.
pub fn unit_crossings(points: &[RatioPoint]) -> Vec<UnitCrossing> {
    points
        .windows(2)
        .filter_map(|w| {
            let (a, b) = (&w[0], &w[1]);
            let (da, db) = (a.ratio - 1.0, b.ratio - 1.0);
            let crosses = da * db < 0.0 || (db == 0.0 && da != 0.0);
            if !(da.is_finite() && db.is_finite() && crosses) {
                return None;
            }
            let t = da / (da - db);
            let span = b.x - a.x;
            let slope = (b.ratio - a.ratio) / span;
            let sigma =
                ((1.0 - t).powi(2) * a.stderr.powi(2) + t.powi(2) * b.stderr.powi(2)).sqrt();
            Some(UnitCrossing {
                x: a.x + t * span,
                x_stderr: sigma / slope.abs(),
            })
        })
        .collect()
}
