//! The gain sources of `[observer]` and `[controller]`: exactly one of coefficients, poles or
//! a bandwidth, with the count `p` asks for.

use super::Ctx;
use crate::error::Result;
use crate::spec::types::{GainSource, Num, Pole, MAX_GAIN, MAX_POLE};

impl Ctx<'_> {
    /// A bandwidth (`observer.bandwidth`, `controller.bandwidth`): `0 < w <= MAX_POLE` (rad/s).
    pub(in crate::spec) fn bandwidth(&self, field: &str, v: f64) -> Result<Num> {
        self.positive(field, v, MAX_POLE)
    }

    fn poles(&self, table: &str, raw: &[toml::Value]) -> Result<Vec<Pole>> {
        let mut poles = Vec::with_capacity(raw.len());
        for (i, v) in raw.iter().enumerate() {
            let field = format!("{table}.poles[{i}]");
            let pole = match v {
                toml::Value::Table(t) => {
                    for key in t.keys() {
                        if key != "re" && key != "im" {
                            return self.err(
                                &field,
                                format!(
                                    "unknown key `{key}`; a complex pole is {{ re = .., im = .. }}"
                                ),
                            );
                        }
                    }
                    let get = |k: &str| -> Result<f64> {
                        match t.get(k) {
                            Some(x) => self.number(&format!("{field}.{k}"), x),
                            None => self.err(
                                &field,
                                format!("missing `{k}`; a complex pole is {{ re = .., im = .. }}"),
                            ),
                        }
                    };
                    let re = self.bounded(&format!("{field}.re"), get("re")?, MAX_POLE)?;
                    let im = self.bounded(&format!("{field}.im"), get("im")?, MAX_POLE)?;
                    if im.value == 0.0 {
                        return self.err(
                            format!("{field}.im"),
                            "must be non-zero; write a real pole as a plain number",
                        );
                    }
                    Pole::Pair { re, im }
                }
                other => Pole::Real(self.bounded(&field, self.number(&field, other)?, MAX_POLE)?),
            };
            let re = match &pole {
                Pole::Real(r) => r.value,
                Pole::Pair { re, .. } => re.value,
            };
            if re >= 0.0 {
                return self.err(&field, format!("real part {re} must be < 0 (a pole in the closed right half-plane is not stable)"));
            }
            if let Pole::Pair { re, im } = &pole {
                let conj_listed = poles.iter().any(|q: &Pole| {
                    matches!(q, Pole::Pair { re: r2, im: i2 } if r2.exact == re.exact && i2.exact == -im.exact.clone())
                });
                if conj_listed {
                    return self.err(&field, format!(
                        "{} {:+}i is the conjugate of an earlier entry: a complex entry already stands for its conjugate pair, list it once",
                        re.value, im.value
                    ));
                }
            }
            poles.push(pole);
        }
        Ok(poles)
    }

    /// Exactly one of coefficients / poles / bandwidth, with the expected count.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn gain_source(
        &self,
        table: &str,
        coeff_name: &str,
        count: usize,
        coeffs: Option<Vec<f64>>,
        poles: Option<Vec<toml::Value>>,
        bandwidth: Option<f64>,
    ) -> Result<GainSource> {
        let given: Vec<&str> = [
            coeffs.as_ref().map(|_| coeff_name),
            poles.as_ref().map(|_| "poles"),
            bandwidth.as_ref().map(|_| "bandwidth"),
        ]
        .into_iter()
        .flatten()
        .collect();
        if given.len() > 1 {
            return self.err(
                table,
                format!(
                    "give exactly one of `{coeff_name}`, `poles`, `bandwidth`; got {}",
                    given.join(" and ")
                ),
            );
        }
        if let Some(c) = coeffs {
            if c.len() != count {
                return self.err(
                    format!("{table}.{coeff_name}"),
                    format!(
                        "needs {count} values for p = {}, got {}",
                        self.p_of(table, count),
                        c.len()
                    ),
                );
            }
            let nums = c
                .iter()
                .enumerate()
                .map(|(i, &v)| self.bounded(&format!("{table}.{coeff_name}[{i}]"), v, MAX_GAIN))
                .collect::<Result<Vec<_>>>()?;
            return Ok(GainSource::Coefficients(nums));
        }
        if let Some(raw) = poles {
            let poles = self.poles(table, &raw)?;
            let n: usize = poles
                .iter()
                .map(|p| if matches!(p, Pole::Real(_)) { 1 } else { 2 })
                .sum();
            if n != count {
                return self.err(
                    format!("{table}.poles"),
                    format!(
                        "needs {count} poles for p = {} (a complex entry counts twice), got {n}",
                        self.p_of(table, count)
                    ),
                );
            }
            return Ok(GainSource::Poles(poles));
        }
        if let Some(bw) = bandwidth {
            return Ok(GainSource::Bandwidth(
                self.bandwidth(&format!("{table}.bandwidth"), bw)?,
            ));
        }
        if count == 0 {
            return Ok(GainSource::Coefficients(Vec::new()));
        }
        self.err(
            table,
            format!("one of `{coeff_name}` ({count} values), `poles` or `bandwidth` is required"),
        )
    }

    fn p_of(&self, table: &str, count: usize) -> usize {
        if table == "observer" {
            count - 1
        } else {
            count + 1
        }
    }
}
