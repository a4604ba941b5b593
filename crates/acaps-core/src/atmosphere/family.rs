//! A family of density profiles: GRAM Monte Carlo output, many perturbed
//! profiles in one file, for Monte Carlo work to sample from.
//!
//! Format (Mars-, Venus-, Titan-GRAM "LAT*.txt" outputs): one `#` header
//! line naming the columns (`Var_X DENSLO DENSAV DENSHI DENSTOT …`), then the
//! profiles one after the other, each a block of rows with increasing
//! `Var_X` (the height, km by default); a new profile starts where `Var_X`
//! stops increasing. Per row, `DENSAV` is the mean density, `DENSLO` /
//! `DENSHI` the mean ∓ 1σ, `DENSTOT` the perturbed (mean + perturbation)
//! density of that Monte Carlo sample, all kg/m³.

use std::path::Path;

use super::import::{data_lines, parse_number, read};
use super::{AltitudeUnit, AtmosphereError, Table};

/// Which density of a GRAM Monte Carlo row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GramDensity {
    /// `DENSLO`: mean − 1σ.
    Low,
    /// `DENSAV`: the mean.
    Mean,
    /// `DENSHI`: mean + 1σ.
    High,
    /// `DENSTOT`: the perturbed density of the sample (the usual choice).
    Total,
}

impl GramDensity {
    /// Column names, in the order Low, Mean, High, Total.
    pub const NAMES: &'static [&'static str] = &["DENSLO", "DENSAV", "DENSHI", "DENSTOT"];
    const ALL: [GramDensity; 4] = [Self::Low, Self::Mean, Self::High, Self::Total];

    /// The column name, e.g. `"DENSTOT"`.
    pub fn column(self) -> &'static str {
        Self::NAMES[self as usize]
    }
    /// From a column name (case-insensitive).
    ///
    /// ```
    /// use acaps_core::atmosphere::GramDensity;
    /// assert_eq!(GramDensity::parse("denstot"), Some(GramDensity::Total));
    /// assert_eq!(GramDensity::parse("DENS"), None);
    /// ```
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL
            .into_iter()
            .find(|d| d.column().eq_ignore_ascii_case(name))
    }
}

/// One profile of a family: altitudes (m, increasing) and the four densities.
#[derive(Debug, Clone, PartialEq)]
struct Profile {
    altitudes_m: Vec<f64>,
    /// Indexed by `GramDensity as usize`.
    densities_kg_m3: [Vec<f64>; 4],
    /// First file line of the profile (for messages).
    first_line: usize,
}

/// A family of perturbed density profiles (GRAM Monte Carlo output).
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileFamily {
    /// File path or name; used in messages.
    pub name: String,
    profiles: Vec<Profile>,
}

impl ProfileFamily {
    /// Parses GRAM Monte Carlo output (see the module doc). The altitude is
    /// the column `altitude_column` (GRAM: `Var_X`) in `altitude_unit`.
    ///
    /// ```
    /// use acaps_core::atmosphere::{AltitudeUnit, GramDensity, ProfileFamily};
    /// let text = "# Var_X DENSLO DENSAV DENSHI DENSTOT\n0 0.9 1.0 1.1 1.05\n10 0.09 0.1 0.11 0.12\n\
    ///             0 0.9 1.0 1.1 0.97\n10 0.09 0.1 0.11 0.08\n";
    /// let f = ProfileFamily::from_gram_monte_carlo_str("demo", text, "Var_X", AltitudeUnit::Kilometers).unwrap();
    /// assert_eq!(f.len(), 2);
    /// let t = f.profile(1, GramDensity::Total).unwrap();
    /// assert_eq!(t.densities_kg_m3(), &[0.97, 0.08]);
    /// ```
    pub fn from_gram_monte_carlo_str(
        name: &str,
        text: &str,
        altitude_column: &str,
        altitude_unit: AltitudeUnit,
    ) -> Result<Self, AtmosphereError> {
        let header: Vec<&str> = text
            .lines()
            .map(str::trim)
            .find(|l| l.starts_with('#') && l.split_whitespace().any(|w| w.eq_ignore_ascii_case("DENSTOT")))
            .map(|l| l.trim_start_matches('#').split_whitespace().collect())
            .ok_or_else(|| AtmosphereError::Format {
                source_name: name.to_string(),
                message: format!(
                    "no `#` header line naming the GRAM Monte Carlo columns ({} and the altitude column)",
                    GramDensity::NAMES.join(", ")
                ),
            })?;
        let find = |field: &str, column: &str| {
            header
                .iter()
                .position(|h| h.eq_ignore_ascii_case(column))
                .ok_or_else(|| AtmosphereError::Column {
                    source_name: name.to_string(),
                    field: field.to_string(),
                    value: format!("{column:?}"),
                    message: format!("no such column; the header has {}", header.join(" ")),
                })
        };
        let altitude = find("altitude_column", altitude_column)?;
        let mut density_cols = [0; 4];
        for (d, col) in GramDensity::ALL.iter().zip(density_cols.iter_mut()) {
            *col = find("density", d.column())?;
        }
        let scale = altitude_unit.meters();
        let mut profiles: Vec<Profile> = Vec::new();
        for (line_no, fields) in data_lines(text) {
            let get = |c: usize| {
                let raw = fields.get(c).copied().unwrap_or("");
                parse_number(raw).ok_or_else(|| AtmosphereError::Format {
                    source_name: name.to_string(),
                    message: format!(
                        "line {line_no}, column {c} ({}): `{raw}` is not a number",
                        header.get(c).unwrap_or(&"?")
                    ),
                })
            };
            let h = get(altitude)? * scale;
            let starts_new = profiles
                .last()
                .and_then(|p| p.altitudes_m.last())
                .is_none_or(|&last| h <= last);
            if starts_new {
                profiles.push(Profile {
                    altitudes_m: Vec::new(),
                    densities_kg_m3: Default::default(),
                    first_line: line_no,
                });
            }
            let Some(p) = profiles.last_mut() else {
                continue;
            };
            p.altitudes_m.push(h);
            for (k, &c) in density_cols.iter().enumerate() {
                p.densities_kg_m3[k].push(get(c)?);
            }
        }
        if profiles.is_empty() {
            return Err(AtmosphereError::Format {
                source_name: name.to_string(),
                message: "no data lines".into(),
            });
        }
        let family = Self {
            name: name.to_string(),
            profiles,
        };
        // Every profile must make a valid table (≥ 2 shells, positive densities).
        for i in 0..family.len() {
            for d in GramDensity::ALL {
                family.profile(i, d)?;
            }
        }
        Ok(family)
    }

    /// Reads a GRAM Monte Carlo file; the path is the name. GRAM's own files
    /// have the altitude in `Var_X`, km.
    pub fn from_gram_monte_carlo_file(
        path: &Path,
        altitude_column: &str,
        altitude_unit: AltitudeUnit,
    ) -> Result<Self, AtmosphereError> {
        let text = read(path)?;
        Self::from_gram_monte_carlo_str(
            &path.display().to_string(),
            &text,
            altitude_column,
            altitude_unit,
        )
    }

    /// Number of profiles.
    pub fn len(&self) -> usize {
        self.profiles.len()
    }
    /// Always false (a family has at least one profile).
    pub fn is_empty(&self) -> bool {
        self.profiles.is_empty()
    }
    /// Altitudes of profile `index`, m.
    pub fn altitudes_m(&self, index: usize) -> Option<&[f64]> {
        self.profiles.get(index).map(|p| p.altitudes_m.as_slice())
    }
    /// Densities `which` of profile `index`, kg/m³.
    pub fn densities_kg_m3(&self, index: usize, which: GramDensity) -> Option<&[f64]> {
        self.profiles
            .get(index)
            .map(|p| p.densities_kg_m3[which as usize].as_slice())
    }

    /// Profile `index` (0-based) as a table of density `which`, named
    /// `"<file> profile <index> <COLUMN>"`.
    pub fn profile(&self, index: usize, which: GramDensity) -> Result<Table, AtmosphereError> {
        let Some(p) = self.profiles.get(index) else {
            return Err(AtmosphereError::Column {
                source_name: self.name.clone(),
                field: "profile".into(),
                value: index.to_string(),
                message: format!(
                    "the file has {} profiles, numbered 0 to {}",
                    self.len(),
                    self.len().saturating_sub(1)
                ),
            });
        };
        let name = format!("{} profile {index} {}", self.name, which.column());
        Table::new(
            name,
            p.altitudes_m.clone(),
            p.densities_kg_m3[which as usize].clone(),
            None,
            None,
            None,
        )
        .map_err(|e| AtmosphereError::Format {
            source_name: self.name.clone(),
            message: format!("profile {index} (from line {}): {e}", p.first_line),
        })
    }
}
