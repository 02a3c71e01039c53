//! Trains as lists of axle loads (for the moving-load methods of thesis ch. 5-6).
//!
//! The built-in X2000 is the Ledsgård test train of thesis Table 5.2 (§5.3): a power car,
//! three coaches and a driving trailer, 20 axles. Its geometry (Table 5.3's figure is not in the
//! text) uses public X2 vehicle dimensions, an approximation: power car 17.75 m long, bogie
//! centres 8.975 m apart; coaches and driving trailer 24.95 m, bogie centres 17.70 m; bogie
//! wheelbase 2.90 m.

use crate::error::ParameterError;

/// One axle: its distance behind the front of the train and its load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axle {
    /// Distance behind the train front (m), >= 0.
    pub position: f64,
    /// Vertical load of the axle (N, both wheels), > 0.
    pub load: f64,
}

/// A train: its axles, ordered from the front, and its overall length.
#[derive(Debug, Clone, PartialEq)]
pub struct Train {
    axles: Vec<Axle>,
    /// Front to rear end (m), at least the last axle's position.
    length: f64,
}

/// X2000 axle loads (kN), thesis Table 5.2: power car, three coaches, driving trailer.
const X2000_LOADS_KN: [f64; 20] = [
    188.5, 183.0, 185.7, 185.7, 122.0, 122.0, 122.0, 122.0, 125.0, 125.0, 125.0, 125.0, 122.0,
    122.0, 122.0, 122.0, 143.2, 143.2, 119.0, 167.5,
];
/// X2000 power-car length (m) and its axle positions from its front (m).
const X2000_POWER_CAR: (f64, [f64; 4]) = (17.75, [2.9375, 5.8375, 11.9125, 14.8125]);
/// X2000 coach length (m) and its axle positions from its front (m).
const X2000_COACH: (f64, [f64; 4]) = (24.95, [2.175, 5.075, 19.875, 22.775]);

impl Train {
    /// A train of `axles` (any order; sorted from the front), as long as its last axle's
    /// position. Errors for no axles, a load that is not finite and positive, or a position that
    /// is not finite and >= 0.
    pub fn new(mut axles: Vec<Axle>) -> Result<Self, ParameterError> {
        if axles.is_empty() {
            return Err(ParameterError::new(
                "axles",
                0.0,
                "a train needs at least one axle",
            ));
        }
        for (i, a) in axles.iter().enumerate() {
            let loc = format!("axle {}", i + 1);
            crate::error::positive("load", a.load).map_err(|e| e.within(&loc))?;
            crate::error::non_negative("position", a.position).map_err(|e| e.within(&loc))?;
        }
        axles.sort_by(|a, b| a.position.total_cmp(&b.position));
        let length = axles[axles.len() - 1].position;
        Ok(Self { axles, length })
    }

    /// The X2000 test train of Ledsgård (see the module docs).
    pub fn x2000() -> Self {
        Self::x2000_with_coach_length(X2000_COACH.0).expect("the built-in coach length is valid")
    }

    /// The X2000 with coaches (and driving trailer) of length `coach_length` (m) instead of
    /// 24.95 m: each coach's axle positions are scaled by `coach_length / 24.95` (bogie centres
    /// and wheelbases grow in proportion, an approximation of a longer carriage).
    pub fn x2000_with_coach_length(coach_length: f64) -> Result<Self, ParameterError> {
        crate::error::positive("coach_length", coach_length)?;
        let scale = coach_length / X2000_COACH.0;
        let mut positions: Vec<f64> = X2000_POWER_CAR.1.to_vec();
        for n in 0..4 {
            let start = X2000_POWER_CAR.0 + coach_length * n as f64;
            positions.extend(X2000_COACH.1.iter().map(|p| start + p * scale));
        }
        let axles = positions
            .into_iter()
            .zip(X2000_LOADS_KN)
            .map(|(position, kn)| Axle {
                position,
                load: kn * 1e3,
            })
            .collect();
        let mut train = Self::new(axles)?;
        train.length = X2000_POWER_CAR.0 + 4.0 * coach_length;
        Ok(train)
    }

    /// The same train running the other way: positions measured from the other end
    /// (`length - position`), so the axle order and loads are flipped.
    pub fn reversed(&self) -> Self {
        let axles = self
            .axles
            .iter()
            .rev()
            .map(|a| Axle {
                position: self.length - a.position,
                load: a.load,
            })
            .collect();
        Self {
            axles,
            length: self.length,
        }
    }

    /// Overall length, front to rear end (m).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The axles, from the front.
    pub fn axles(&self) -> &[Axle] {
        &self.axles
    }

    /// Sum of the axle loads (N).
    pub fn total_load(&self) -> f64 {
        self.axles.iter().map(|a| a.load).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn x2000_has_the_table_5_2_axles_and_geometry() {
        let t = Train::x2000();
        let a = t.axles();
        assert_eq!(a.len(), 20);
        // 742.9 (power car) + 488 + 500 + 488 (coaches) + 572.9 (driving trailer) kN.
        assert!(
            (t.total_load() - 2_791_800.0).abs() < 1e-6,
            "{}",
            t.total_load()
        );
        assert!((t.length() - (17.75 + 4.0 * 24.95)).abs() < 1e-12);
        assert_eq!((a[0].position, a[0].load), (2.9375, 188.5e3));
        // Last axle of the driving trailer: 17.75 + 3 x 24.95 + 22.775 m.
        assert!((a[19].position - (17.75 + 3.0 * 24.95 + 22.775)).abs() < 1e-12);
        assert_eq!(a[19].load, 167.5e3);
        // Coach bogie centres 17.70 m apart, wheelbase 2.90 m.
        let centre = |i: usize| 0.5 * (a[i].position + a[i + 1].position);
        assert!((centre(6) - centre(4) - 17.70).abs() < 1e-12);
        assert!((a[5].position - a[4].position - 2.90).abs() < 1e-12);
    }

    #[test]
    fn reversed_and_longer_coaches() {
        let t = Train::x2000();
        let r = t.reversed();
        let back = r.reversed();
        for (x, y) in back.axles().iter().zip(t.axles()) {
            assert!((x.position - y.position).abs() < 1e-9 && x.load == y.load);
        }
        // The driving trailer leads: its rear axle is 24.95 - 22.775 = 2.175 m behind the front.
        assert_eq!(r.axles()[0].load, 167.5e3);
        assert!((r.axles()[0].position - 2.175).abs() < 1e-9);
        let long = Train::x2000_with_coach_length(27.3).unwrap();
        assert_eq!(long.axles().len(), 20);
        let last = long.axles()[19].position;
        assert!((last - (17.75 + 3.0 * 27.3 + 22.775 * 27.3 / 24.95)).abs() < 1e-9);
        assert!(Train::new(vec![]).is_err());
        let nan = Train::new(vec![Axle {
            position: 0.0,
            load: f64::NAN,
        }])
        .unwrap_err();
        assert_eq!(nan.name, "axle 1: load");
    }
}
