//! The components an ensemble can vary, by name: the initial state of a basin map
//! ([`StartComponent`]: φ, θ, ψ, v, ω) and the initial guess of a Newton map
//! ([`GuessComponent`]: the spiral's unknowns θ, φ, ω3, V, α, β). Each knows its index in its
//! vector, its dimension and the unit and column name of the tables.

use crate::units::Dimension;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// A name that is not one of the components of its kind.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{name}: unknown component; choose from {}", allowed.join(", "))]
pub struct UnknownComponent {
    pub name: String,
    pub allowed: Vec<&'static str>,
}

/// A component that can be varied over an ensemble.
pub trait Component: Copy + Eq + std::fmt::Debug + Send + Sync + 'static {
    /// Every component of this kind, in the order of the help text.
    const ALL: &'static [Self];
    /// The name given to `--vary` (`phi`, `V`, …).
    fn name(self) -> &'static str;
    /// Index in the vector it is a component of.
    fn index(self) -> usize;
    fn dimension(self) -> Dimension;
    /// The column of the tables holding its value (display unit in the name).
    fn column(self) -> &'static str;
    /// The display unit's suffix (`deg`, `m_s`, `rad_s`).
    fn unit(self) -> &'static str {
        match self.dimension() {
            Dimension::ANGLE => "deg",
            Dimension::SPEED => "m_s",
            _ => "rad_s",
        }
    }
    /// Factor from SI to the display unit (1/DEG for angles, 1 otherwise).
    fn display_factor(self) -> f64 {
        match self.dimension() {
            Dimension::ANGLE => 1.0 / DEG,
            _ => 1.0,
        }
    }
    /// The component called `name`.
    fn from_name(name: &str) -> Result<Self, UnknownComponent> {
        Self::ALL
            .iter()
            .copied()
            .find(|c| c.name() == name)
            .ok_or_else(|| UnknownComponent { name: name.to_string(), allowed: Self::ALL.iter().map(|c| c.name()).collect() })
    }
}

/// A component of a basin map's initial state (φ, θ, ψ, v1, v2, v3, ω1, ω2, ω3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StartComponent {
    Phi,
    Theta,
    Psi,
    V1,
    V2,
    V3,
    W1,
    W2,
    W3,
}

impl Component for StartComponent {
    const ALL: &'static [Self] = &[Self::Phi, Self::Theta, Self::Psi, Self::V1, Self::V2, Self::V3, Self::W1, Self::W2, Self::W3];
    fn name(self) -> &'static str {
        ["phi", "theta", "psi", "v1", "v2", "v3", "w1", "w2", "w3"][self.index()]
    }
    /// Index in (φ, θ, ψ, v1, v2, v3, ω1, ω2, ω3).
    fn index(self) -> usize {
        self as usize
    }
    fn dimension(self) -> Dimension {
        match self.index() {
            0..=2 => Dimension::ANGLE,
            3..=5 => Dimension::SPEED,
            _ => Dimension::ANGULAR_RATE,
        }
    }
    fn column(self) -> &'static str {
        ["phi0_deg", "theta0_deg", "psi0_deg", "v10_m_s", "v20_m_s", "v30_m_s", "w10_rad_s", "w20_rad_s", "w30_rad_s"][self.index()]
    }
}

/// A component of a Newton map's initial guess, the spiral's unknowns (θ, φ, ω3, V, α, β).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GuessComponent {
    Theta,
    Phi,
    W3,
    V,
    Alpha,
    Beta,
}

impl Component for GuessComponent {
    const ALL: &'static [Self] = &[Self::Theta, Self::Phi, Self::W3, Self::V, Self::Alpha, Self::Beta];
    fn name(self) -> &'static str {
        ["theta", "phi", "w3", "V", "alpha", "beta"][self.index()]
    }
    /// Index in the spiral state (θ, φ, ω3, V, α, β).
    fn index(self) -> usize {
        self as usize
    }
    fn dimension(self) -> Dimension {
        match self {
            Self::W3 => Dimension::ANGULAR_RATE,
            Self::V => Dimension::SPEED,
            _ => Dimension::ANGLE,
        }
    }
    fn column(self) -> &'static str {
        ["theta_deg", "phi_deg", "w3_rad_s", "V_m_s", "alpha_deg", "beta_deg"][self.index()]
    }
}

/// The varied components of one point and their values (display units), in the order of the
/// grid's axes; serialized as one entry per component under its column name.
#[derive(Debug, Clone, PartialEq)]
pub struct Values<C: Component>(pub Vec<(C, f64)>);

impl<C: Component> Values<C> {
    /// The components `cs` at the point `p` (SI, in the same order), in display units.
    pub fn at(cs: &[C], p: &[f64]) -> Self {
        // key columns: the decimals the grid was given in, without conversion noise
        Values(cs.iter().zip(p).map(|(c, x)| (*c, crate::units::decimal::snap(x * c.display_factor()))).collect())
    }
}

#[cfg(feature = "serde")]
impl<C: Component> serde::Serialize for Values<C> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (c, v) in &self.0 {
            m.serialize_entry(c.column(), v)?;
        }
        m.end()
    }
}

/// The components named in `names`, in order; a name given twice is refused.
pub fn from_names<C: Component>(names: &[&str]) -> Result<Vec<C>, NameError> {
    let mut out: Vec<C> = Vec::with_capacity(names.len());
    for n in names {
        let c = C::from_name(n).map_err(NameError::Unknown)?;
        if out.contains(&c) {
            return Err(NameError::Twice(c.name()));
        }
        out.push(c);
    }
    Ok(out)
}

/// A list of component names that cannot be used.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NameError {
    #[error(transparent)]
    Unknown(UnknownComponent),
    #[error("{0}: given twice")]
    Twice(&'static str),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_map_to_their_indices_and_columns() {
        assert_eq!(StartComponent::from_name("v2").unwrap().index(), 4);
        assert_eq!(StartComponent::from_name("w3").unwrap().column(), "w30_rad_s");
        assert_eq!(GuessComponent::from_name("V").unwrap().index(), 3);
        assert_eq!(GuessComponent::from_name("alpha").unwrap().column(), "alpha_deg");
        for c in StartComponent::ALL {
            assert_eq!(c.column(), format!("{}0_{}", c.name(), c.unit()));
        }
        for c in GuessComponent::ALL {
            assert_eq!(c.column(), format!("{}_{}", c.name(), c.unit()));
        }
        let e = GuessComponent::from_name("gamma").unwrap_err();
        assert_eq!(e.to_string(), "gamma: unknown component; choose from theta, phi, w3, V, alpha, beta");
        assert_eq!(from_names::<StartComponent>(&["phi", "phi"]), Err(NameError::Twice("phi")));
    }
}
