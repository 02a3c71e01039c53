//! The subcommands a case file is for, and the rule that tells them from its sections: the
//! one rule the command line and the Python package (`critvel.run`) both follow.

use anyhow::{bail, Result};

use crate::Case;

/// A subcommand of `critvel` that reads a case file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Subcommand {
    /// `critvel speed`: the dispersion method (thesis ch. 4).
    Speed,
    /// `critvel screen`: many sites along a line (thesis §4.5).
    Screen,
    /// `critvel study`: random profiles and sweeps (thesis §4.4).
    Study,
    /// `critvel daf`: the semi-analytical moving train (thesis ch. 5).
    Daf,
    /// `critvel fem`: the 3D finite-element model (thesis ch. 6).
    Fem,
}

impl Subcommand {
    /// Every subcommand, in the order `critvel --help` lists them.
    pub const ALL: [Self; 5] = [Self::Speed, Self::Screen, Self::Study, Self::Daf, Self::Fem];

    /// The name on the command line (`speed`, `screen`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Self::Speed => "speed",
            Self::Screen => "screen",
            Self::Study => "study",
            Self::Daf => "daf",
            Self::Fem => "fem",
        }
    }

    /// The subcommand called `name`, or an error listing the names.
    pub fn from_name(name: &str) -> Result<Self> {
        match Self::ALL.into_iter().find(|c| c.name() == name) {
            Some(command) => Ok(command),
            None => {
                let names: Vec<&str> = Self::ALL.iter().map(|c| c.name()).collect();
                bail!("command = \"{name}\": must be one of {}", names.join(", "))
            }
        }
    }
}

impl Case {
    /// The subcommand this case is for: the one whose section it has (`[fem]`; `[daf]` or
    /// `[foundation]`; `[screen]`; `[study]`), `speed` when it has none of them. A case with
    /// the sections of several is an error that lists them.
    pub fn subcommand(&self) -> Result<Subcommand> {
        let raw = &self.raw;
        let sections = [
            (raw.fem.is_some(), Subcommand::Fem),
            (
                raw.daf.is_some() || raw.foundation.is_some(),
                Subcommand::Daf,
            ),
            (raw.screen.is_some(), Subcommand::Screen),
            (raw.study.is_some(), Subcommand::Study),
        ];
        let found: Vec<Subcommand> = sections
            .iter()
            .filter(|(has, _)| *has)
            .map(|(_, c)| *c)
            .collect();
        match found.as_slice() {
            [] => Ok(Subcommand::Speed),
            [one] => Ok(*one),
            many => bail!(
                "the case file has the sections of {}: name the command",
                many.iter()
                    .map(|c| c.name())
                    .collect::<Vec<_>>()
                    .join(" and ")
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_names_list_the_commands() {
        for command in Subcommand::ALL {
            assert_eq!(Subcommand::from_name(command.name()).unwrap(), command);
        }
        let e = Subcommand::from_name("run").unwrap_err().to_string();
        assert!(e.contains("speed, screen, study, daf, fem"), "{e}");
    }

    #[test]
    fn the_sections_tell_the_subcommand() {
        let soil = "[[soil.layers]]\nyoungs_modulus = 1e8\npoisson_ratio = 0.3\ndensity = 2000.0\n";
        let speed = Case::parse(soil).unwrap();
        assert_eq!(speed.subcommand().unwrap(), Subcommand::Speed);
        let study = Case::parse(&format!("{soil}[study]\ncount = 10\n")).unwrap();
        assert_eq!(study.subcommand().unwrap(), Subcommand::Study);
        let both = Case::parse(&format!(
            "{soil}[study]\ncount = 10\n[daf]\nspeeds = [10.0]\n"
        ));
        let e = both.unwrap().subcommand().unwrap_err().to_string();
        assert!(e.contains("daf and study"), "{e}");
    }
}
