//! The structured hexahedral grid of the 3D model (thesis §6.5.1): node coordinates along x
//! (the track), y (across, y = 0 the symmetry plane under the track centre of the half model)
//! and z (depth, 0 at the surface, increasing downward), each axis graded independently; an
//! element (i, j, k) is the box between nodes i..i+1, j..j+1, k..k+1.
//!
//! Nodes are numbered x fastest, n = i + (nx + 1) (j + (ny + 1) k), so the elements of one
//! (j, k) row are contiguous in memory and share their shape when x is uniform.

use crate::error::ParameterError;

/// Node coordinates along one axis (m), strictly increasing, at least two.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis(Vec<f64>);

impl Axis {
    /// An axis through the given node coordinates (strictly increasing, finite, >= 2).
    pub fn new(nodes: Vec<f64>) -> Result<Self, ParameterError> {
        if nodes.len() < 2 {
            return Err(ParameterError::new(
                "nodes",
                nodes.len() as f64,
                "an axis needs at least two nodes",
            ));
        }
        for w in nodes.windows(2) {
            if !(w[0].is_finite() && w[1].is_finite() && w[1] > w[0]) {
                return Err(ParameterError::new(
                    "nodes",
                    w[1],
                    format!("node coordinates must increase strictly (after {})", w[0]),
                ));
            }
        }
        Ok(Self(nodes))
    }

    /// `count` equal elements over [start, start + length].
    pub fn uniform(start: f64, length: f64, count: usize) -> Result<Self, ParameterError> {
        crate::error::positive("length", length)?;
        let n = count.max(1);
        Self::new(
            (0..=n)
                .map(|i| start + length * i as f64 / n as f64)
                .collect(),
        )
    }

    /// Elements of size `size` (m) over [start, start + fine_length], then growing by
    /// `stretch` (>= 1, the thesis' stretching factor 1.2) per element, never beyond
    /// `max_size` (m; infinity for no cap), up to start + length; the graded sizes are scaled
    /// so that the last node falls on the end.
    pub fn graded(
        start: f64,
        fine_length: f64,
        size: f64,
        length: f64,
        stretch: f64,
        max_size: f64,
    ) -> Result<Self, ParameterError> {
        crate::error::positive("size", size)?;
        crate::error::positive("length", length)?;
        crate::error::non_negative("fine_length", fine_length)?;
        if !(1.0..=3.0).contains(&stretch) {
            return Err(ParameterError::new(
                "stretch",
                stretch,
                "must be between 1 and 3 (the thesis grades by 1.2)",
            ));
        }
        let fine = ((fine_length.min(length) / size).round() as usize).max(1);
        let fine_end = (fine as f64 * size).min(length);
        let mut nodes: Vec<f64> = (0..=fine)
            .map(|i| start + fine_end * i as f64 / fine as f64)
            .collect();
        let rest = length - fine_end;
        if rest > 1e-9 * length {
            let mut sizes = Vec::new();
            let (mut h, mut total) = (size, 0.0);
            while total < rest {
                h = (h * stretch).min(max_size.max(size));
                sizes.push(h);
                total += h;
            }
            let scale = rest / total;
            let mut x = start + fine_end;
            for h in sizes {
                x += h * scale;
                nodes.push(x);
            }
            let n = nodes.len();
            nodes[n - 1] = start + length;
        }
        Self::new(nodes)
    }

    /// Node coordinates.
    pub fn nodes(&self) -> &[f64] {
        &self.0
    }

    /// Number of elements (nodes - 1).
    pub fn elements(&self) -> usize {
        self.0.len() - 1
    }

    /// Size of element `i` (m).
    pub fn size(&self, i: usize) -> f64 {
        self.0[i + 1] - self.0[i]
    }
}

/// A structured grid of boxes.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Along the track.
    pub x: Axis,
    /// Across the track (0 = symmetry plane).
    pub y: Axis,
    /// Depth (0 = surface).
    pub z: Axis,
}

impl Grid {
    /// Numbers of elements along x, y, z.
    pub fn shape(&self) -> [usize; 3] {
        [self.x.elements(), self.y.elements(), self.z.elements()]
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.x.nodes().len() * self.y.nodes().len() * self.z.nodes().len()
    }

    /// Number of elements.
    pub fn element_count(&self) -> usize {
        let [a, b, c] = self.shape();
        a * b * c
    }

    /// Node index of (i, j, k).
    #[inline]
    pub fn node(&self, i: usize, j: usize, k: usize) -> usize {
        let (nx, ny) = (self.x.nodes().len(), self.y.nodes().len());
        i + nx * (j + ny * k)
    }

    /// Element index of (i, j, k), the same order as the nodes.
    #[inline]
    pub fn element(&self, i: usize, j: usize, k: usize) -> usize {
        let [ex, ey, _] = self.shape();
        i + ex * (j + ey * k)
    }

    /// The 8 nodes of element (i, j, k) in the element's local order a = ix + 2 iy + 4 iz.
    #[inline]
    pub fn element_nodes(&self, i: usize, j: usize, k: usize) -> [usize; 8] {
        let mut out = [0; 8];
        for (a, n) in out.iter_mut().enumerate() {
            *n = self.node(i + (a & 1), j + ((a >> 1) & 1), k + ((a >> 2) & 1));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn graded_axis_is_fine_then_grows_and_ends_on_the_length() {
        let a = Axis::graded(0.0, 2.0, 0.25, 12.0, 1.2, f64::INFINITY).unwrap();
        let n = a.nodes();
        assert!((n[n.len() - 1] - 12.0).abs() < 1e-12);
        assert!((n[8] - 2.0).abs() < 1e-12, "8 fine elements of 0.25 m");
        for i in 0..8 {
            assert!((a.size(i) - 0.25).abs() < 1e-12);
        }
        for i in 8..a.elements() - 1 {
            assert!(
                (a.size(i + 1) / a.size(i) - 1.2).abs() < 1e-9,
                "stretch 1.2"
            );
        }
        assert!(Axis::graded(0.0, 1.0, 0.1, 5.0, 0.9, f64::INFINITY).is_err());
        assert!(Axis::new(vec![0.0, 1.0, 1.0]).is_err());
    }
}
