//! The layered soil (thesis eq. 2.1-2.3): `Layer`, `HalfSpace` and `Soil`.

use critvel_core::physics::soil::{Layer as CoreLayer, Material, Profile};
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::{errors, Reduced};

/// The material of a layer or half-space from Young's modulus or the shear-wave speed, each
/// value first held to the trusted domain (`critvel_core::domain`) as a case file's layer is,
/// with the same message.
fn material(
    youngs_modulus: Option<f64>,
    shear_wave_speed: Option<f64>,
    poisson_ratio: f64,
    density: f64,
    damping: f64,
) -> PyResult<Material> {
    match (youngs_modulus, shear_wave_speed) {
        (Some(e), None) => Material::new_in_domain(e, poisson_ratio, density, damping),
        (None, Some(vs)) => {
            Material::from_shear_wave_speed_in_domain(vs, poisson_ratio, density, damping)
        }
        (Some(_), Some(_)) => {
            return Err(errors::input(
                "give either youngs_modulus or shear_wave_speed, not both",
            ))
        }
        (None, None) => {
            return Err(errors::input(
                "youngs_modulus (Pa) or shear_wave_speed (m/s) is required",
            ))
        }
    }
    .map_err(|e| errors::parameter(&e))
}

/// The `#[pymethods]` of `Layer` or `HalfSpace`: the given ones and the material's properties
/// and wave speeds.
macro_rules! with_material_getters {
    (impl $t:ty { $($methods:tt)* }) => {
        #[pymethods]
        impl $t {
            $($methods)*

            /// Young's modulus E (Pa).
            #[getter]
            fn youngs_modulus(&self) -> f64 {
                self.material.youngs_modulus
            }
            /// Poisson's ratio nu (-).
            #[getter]
            fn poisson_ratio(&self) -> f64 {
                self.material.poisson_ratio
            }
            /// Mass density rho (kg/m3).
            #[getter]
            fn density(&self) -> f64 {
                self.material.density
            }
            /// Hysteretic damping ratio xi (-).
            #[getter]
            fn damping(&self) -> f64 {
                self.material.damping
            }
            /// Shear-wave speed V_s (m/s), thesis eq. 2.2.
            #[getter]
            fn shear_wave_speed(&self) -> f64 {
                self.material.shear_wave_speed()
            }
            /// Compression-wave speed V_p (m/s), thesis eq. 2.1.
            #[getter]
            fn p_wave_speed(&self) -> f64 {
                self.material.p_wave_speed()
            }
            /// Rayleigh-wave speed V_R (m/s) of a half-space of this material (the exact root
            /// of the Rayleigh equation).
            #[getter]
            fn rayleigh_wave_speed(&self) -> f64 {
                self.material.rayleigh_wave_speed()
            }
        }
    };
}

/// A soil layer of finite thickness.
///
/// `Layer(thickness, youngs_modulus, poisson_ratio, density, *, shear_wave_speed=None,
/// damping=0.0)`: thickness in m, Young's modulus in Pa (or `shear_wave_speed` in m/s instead),
/// Poisson's ratio in [0, 0.5), density in kg/m3, hysteretic damping ratio in [0, 0.5) (used by
/// `daf` only). Raises `ValueError` naming the key and value, as a case file's
/// `[[soil.layers]]` entry does.
#[pyclass(module = "critvel", frozen)]
#[derive(Clone)]
pub struct Layer {
    pub thickness: f64,
    pub material: Material,
}

with_material_getters! {
impl Layer {
    #[new]
    #[pyo3(signature = (thickness, youngs_modulus=None, poisson_ratio=None, density=None, *, shear_wave_speed=None, damping=0.0))]
    fn new(
        thickness: f64,
        youngs_modulus: Option<f64>,
        poisson_ratio: Option<f64>,
        density: Option<f64>,
        shear_wave_speed: Option<f64>,
        damping: f64,
    ) -> PyResult<Self> {
        let (nu, rho) = required(poisson_ratio, density)?;
        let material = material(youngs_modulus, shear_wave_speed, nu, rho, damping)?;
        let layer = CoreLayer::new(thickness, material)
            .and_then(|l| l.check_domain().map(|()| l))
            .map_err(|e| errors::parameter(&e))?;
        Ok(Self {
            thickness: layer.thickness,
            material,
        })
    }

    /// Thickness h (m).
    #[getter]
    fn thickness(&self) -> f64 {
        self.thickness
    }

    fn __repr__(&self) -> String {
        format!(
            "Layer(thickness={}, youngs_modulus={:?}, poisson_ratio={}, density={}) # V_s = {:.1} m/s",
            self.thickness,
            self.material.youngs_modulus,
            self.material.poisson_ratio,
            self.material.density,
            self.material.shear_wave_speed()
        )
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let s = slf.get();
        let m = s.material;
        let args = (s.thickness, m.youngs_modulus, m.poisson_ratio, m.density);
        Ok((slf.get_type().into_any(), args.into_pyobject(slf.py())?))
    }
}
}

/// The homogeneous half-space under the layers.
///
/// `HalfSpace(youngs_modulus, poisson_ratio, density, *, shear_wave_speed=None, damping=0.0)`:
/// units as for `Layer`.
#[pyclass(module = "critvel", frozen)]
#[derive(Clone)]
pub struct HalfSpace {
    pub material: Material,
}

with_material_getters! {
impl HalfSpace {
    #[new]
    #[pyo3(signature = (youngs_modulus=None, poisson_ratio=None, density=None, *, shear_wave_speed=None, damping=0.0))]
    fn new(
        youngs_modulus: Option<f64>,
        poisson_ratio: Option<f64>,
        density: Option<f64>,
        shear_wave_speed: Option<f64>,
        damping: f64,
    ) -> PyResult<Self> {
        let (nu, rho) = required(poisson_ratio, density)?;
        Ok(Self {
            material: material(youngs_modulus, shear_wave_speed, nu, rho, damping)?,
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "HalfSpace(youngs_modulus={:?}, poisson_ratio={}, density={}) # V_s = {:.1} m/s",
            self.material.youngs_modulus,
            self.material.poisson_ratio,
            self.material.density,
            self.material.shear_wave_speed()
        )
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let m = slf.get().material;
        let args = (m.youngs_modulus, m.poisson_ratio, m.density);
        Ok((slf.get_type().into_any(), args.into_pyobject(slf.py())?))
    }
}
}

fn required(poisson_ratio: Option<f64>, density: Option<f64>) -> PyResult<(f64, f64)> {
    match (poisson_ratio, density) {
        (Some(nu), Some(rho)) => Ok((nu, rho)),
        (None, _) => Err(errors::input("poisson_ratio is required")),
        (_, None) => Err(errors::input("density (kg/m3) is required")),
    }
}

/// A horizontally layered soil: `Soil([Layer, ..., HalfSpace])`, top first, the half-space
/// last (alone for a homogeneous half-space).
#[pyclass(module = "critvel", frozen)]
#[derive(Clone)]
pub struct Soil {
    pub profile: Profile,
}

#[pymethods]
impl Soil {
    #[new]
    fn new(layers: Vec<Bound<'_, PyAny>>) -> PyResult<Self> {
        let Some((last, above)) = layers.split_last() else {
            return Err(errors::input(
                "soil.layers is empty: give at least the half-space (a HalfSpace)",
            ));
        };
        let half_space = last.cast::<HalfSpace>().map_err(|_| {
            errors::input("the last entry of a Soil is the half-space: give a HalfSpace")
        })?;
        let layers = above
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let l = l.cast::<Layer>().map_err(|_| {
                    errors::input(format!(
                        "soil.layers[{}]: give a Layer (only the last entry is a HalfSpace)",
                        i + 1
                    ))
                })?;
                let l = l.get();
                Ok(CoreLayer {
                    thickness: l.thickness,
                    material: l.material,
                })
            })
            .collect::<PyResult<Vec<_>>>()?;
        Ok(Self {
            profile: Profile::new(layers, half_space.get().material),
        })
    }

    /// The finite layers, top first.
    #[getter]
    fn layers(&self) -> Vec<Layer> {
        self.profile
            .layers()
            .iter()
            .map(|l| Layer {
                thickness: l.thickness,
                material: l.material,
            })
            .collect()
    }

    /// The half-space.
    #[getter]
    fn half_space(&self) -> HalfSpace {
        HalfSpace {
            material: *self.profile.half_space_material(),
        }
    }

    /// Depth of the top of the half-space (m).
    #[getter]
    fn depth(&self) -> f64 {
        self.profile.depth()
    }

    /// Shear-wave speeds (m/s) of the layers and the half-space, top first.
    #[getter]
    fn shear_wave_speeds<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v: Vec<f64> = self
            .profile
            .materials()
            .map(Material::shear_wave_speed)
            .collect();
        PyArray1::from_vec(py, v)
    }

    fn __len__(&self) -> usize {
        self.profile.layers().len() + 1
    }

    fn __repr__(&self) -> String {
        let h: Vec<String> = self
            .profile
            .layers()
            .iter()
            .map(|l| format!("{}", l.thickness))
            .collect();
        let vs: Vec<String> = self
            .profile
            .materials()
            .map(|m| format!("{:.1}", m.shear_wave_speed()))
            .collect();
        format!(
            "Soil({} layer(s) over a half-space: thickness [{}] m, V_s [{}] m/s)",
            h.len(),
            h.join(", "),
            vs.join(", ")
        )
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let py = slf.py();
        let s = slf.get();
        let mut items: Vec<Py<PyAny>> = s
            .layers()
            .into_iter()
            .map(|l| Ok(Bound::new(py, l)?.into_any().unbind()))
            .collect::<PyResult<_>>()?;
        items.push(Bound::new(py, s.half_space())?.into_any().unbind());
        Ok((slf.get_type().into_any(), (items,).into_pyobject(py)?))
    }
}
