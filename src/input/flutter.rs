//! `[flutter]`: airspeeds, method and k list.

use crate::flutter::{FlutterSettings, MAX_AIRSPEEDS, Method};

use super::file::FlutterInput;
use super::{Checked, MAX_REDUCED_FREQUENCY, Validator};

impl Validator<'_> {
    /// `[flutter]`: airspeeds (a list, or a range and a count), method and GAF k samples.
    pub(super) fn flutter(&self, f: &FlutterInput) -> Checked<FlutterSettings> {
        let airspeeds = self.flutter_airspeeds(f)?;
        let method = match f.method.as_deref() {
            None | Some("both") => Method::Both,
            Some("eigen") => Method::Eigen,
            Some("pk") => Method::Pk,
            Some(other) => {
                return Err(self.error(
                    "flutter.method",
                    format!("unknown method `{other}`; allowed: \"both\", \"eigen\", \"pk\""),
                ));
            }
        };
        let k = match &f.k {
            Some(ks) => Some(self.flutter_k(ks)?),
            None => None,
        };
        Ok(FlutterSettings {
            airspeeds,
            method,
            k,
        })
    }

    /// The airspeeds: a list, or a range and a count; finite, > 0, increasing.
    fn flutter_airspeeds(&self, f: &FlutterInput) -> Checked<Vec<f64>> {
        let airspeeds = match (&f.airspeeds, &f.airspeed_range, f.n_airspeeds) {
            (Some(_), Some(_), _) | (Some(_), None, Some(_)) => {
                return Err(self.error(
                    "flutter.airspeeds",
                    "give either airspeeds = [..] or airspeed_range = [lo, hi] with n_airspeeds, not both",
                ));
            }
            (Some(v), None, None) => {
                if v.len() < 2 {
                    return Err(self.error(
                        "flutter.airspeeds",
                        format!(
                            "give at least 2 airspeeds ({} TAS), got {}",
                            self.units.speed(),
                            v.len()
                        ),
                    ));
                }
                v.clone()
            }
            (None, Some(r), n) => {
                let [lo, hi] = r[..] else {
                    return Err(self.error(
                        "flutter.airspeed_range",
                        format!(
                            "must be [lo, hi] ({} TAS), got {} numbers",
                            self.units.speed(),
                            r.len()
                        ),
                    ));
                };
                let n = n.unwrap_or(41);
                if !(2..=MAX_AIRSPEEDS as i64).contains(&n) {
                    return Err(self.error(
                        "flutter.n_airspeeds",
                        format!("must be an integer from 2 to {MAX_AIRSPEEDS}, got {n}"),
                    ));
                }
                for v in [lo, hi] {
                    self.finite("flutter.airspeed_range", v)?;
                }
                if !(hi > lo) {
                    return Err(self.error(
                        "flutter.airspeed_range",
                        format!("must be [lo, hi] with hi > lo, got [{lo}, {hi}]"),
                    ));
                }
                (0..n)
                    .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
                    .collect()
            }
            (None, None, Some(_)) => {
                return Err(self.error(
                    "flutter.n_airspeeds",
                    "applies with airspeed_range = [lo, hi] only",
                ));
            }
            (None, None, None) => {
                return Err(self.error(
                    "flutter.airspeeds",
                    "missing: give airspeeds = [..] or airspeed_range = [lo, hi] (true airspeeds)",
                ));
            }
        };
        let key = if f.airspeeds.is_some() {
            "flutter.airspeeds"
        } else {
            "flutter.airspeed_range"
        };
        if airspeeds.len() > MAX_AIRSPEEDS {
            return Err(self.error(
                key,
                format!("{} airspeeds; at most {MAX_AIRSPEEDS}", airspeeds.len()),
            ));
        }
        for (i, &u) in airspeeds.iter().enumerate() {
            self.finite(key, u)?;
            if !(u > 0.0) {
                return Err(self.error(
                    key,
                    format!(
                        "airspeeds must be > 0 ({} TAS), got {u}",
                        self.units.speed()
                    ),
                ));
            }
            if i > 0 && !(u > airspeeds[i - 1]) {
                return Err(self.error(
                    key,
                    format!("airspeeds must increase, got {} then {u}", airspeeds[i - 1]),
                ));
            }
        }
        Ok(airspeeds)
    }

    /// `[flutter] k`: the p-k method's own k samples, sorted, at least 2 above 0.
    fn flutter_k(&self, ks: &[f64]) -> Checked<Vec<f64>> {
        let mut ks = ks.to_vec();
        for &k in &ks {
            self.finite("flutter.k", k)?;
            if !(0.0..=MAX_REDUCED_FREQUENCY).contains(&k) {
                return Err(self.error(
                    "flutter.k",
                    format!("reduced frequencies must be in [0, {MAX_REDUCED_FREQUENCY}], got {k}"),
                ));
            }
        }
        ks.sort_by(f64::total_cmp);
        ks.dedup();
        if ks.iter().filter(|k| **k > 0.0).count() < 2 {
            return Err(self.error(
                "flutter.k",
                "give at least 2 distinct reduced frequencies > 0",
            ));
        }
        Ok(ks)
    }
}
