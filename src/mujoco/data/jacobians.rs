//! Jacobians of sites, bodies and points attached to bodies.

use nalgebra::{DMatrix, Vector3};

use super::{ffi, Data, MjError, MjResult};

impl Data {
    /// Jacobians of a site written into `jacp` and `jacr` (3×nv each,
    /// row-major, as MuJoCo lays them out), with no allocation.
    pub fn jac_site_into(&self, site: usize, jacp: &mut [f64], jacr: &mut [f64]) -> MjResult<()> {
        self.check_id("site", site, self.model.nsite())?;
        let n = 3 * self.model.nv();
        if jacp.len() != n || jacr.len() != n {
            return Err(MjError::InvalidArgument(format!(
                "Jacobian buffers need 3·nv = {n} values"
            )));
        }
        // SAFETY: jacp/jacr hold 3*nv doubles; site id checked.
        unsafe {
            ffi::mj_jacSite(
                self.model.as_ptr(),
                self.ptr.as_ptr(),
                jacp.as_mut_ptr(),
                jacr.as_mut_ptr(),
                site as i32,
            )
        };
        Ok(())
    }

    /// Translational and rotational Jacobians (3×nv each) of a world point attached to `body`.
    pub fn jac_point(
        &self,
        body: usize,
        point: &Vector3<f64>,
    ) -> MjResult<(DMatrix<f64>, DMatrix<f64>)> {
        self.check_id("body", body, self.model.nbody())?;
        let nv = self.model.nv();
        let (mut jp, mut jr) = (vec![0.0; 3 * nv], vec![0.0; 3 * nv]);
        // SAFETY: jp/jr hold 3*nv doubles as mj_jac requires; body id checked.
        unsafe {
            ffi::mj_jac(
                self.model.as_ptr(),
                self.ptr.as_ptr(),
                jp.as_mut_ptr(),
                jr.as_mut_ptr(),
                point.as_ptr(),
                body as i32,
            )
        };
        Ok((
            DMatrix::from_row_slice(3, nv, &jp),
            DMatrix::from_row_slice(3, nv, &jr),
        ))
    }

    /// Jacobians of a body frame origin.
    pub fn jac_body(&self, body: usize) -> MjResult<(DMatrix<f64>, DMatrix<f64>)> {
        self.check_id("body", body, self.model.nbody())?;
        let p = Vector3::from_column_slice(&self.xpos()[body * 3..body * 3 + 3]);
        self.jac_point(body, &p)
    }

    /// Jacobians of a site.
    pub fn jac_site(&self, site: usize) -> MjResult<(DMatrix<f64>, DMatrix<f64>)> {
        self.check_id("site", site, self.model.nsite())?;
        let nv = self.model.nv();
        let (mut jp, mut jr) = (vec![0.0; 3 * nv], vec![0.0; 3 * nv]);
        // SAFETY: jp/jr hold 3*nv doubles; site id checked.
        unsafe {
            ffi::mj_jacSite(
                self.model.as_ptr(),
                self.ptr.as_ptr(),
                jp.as_mut_ptr(),
                jr.as_mut_ptr(),
                site as i32,
            )
        };
        Ok((
            DMatrix::from_row_slice(3, nv, &jp),
            DMatrix::from_row_slice(3, nv, &jr),
        ))
    }
}
