//! Solves with `R = M^-1 + R'` without `M^-1` (docs/methods.md, "Large N"), `R'` the sparse near field plus
//! a diagonal shift (`M_m / dt` in the drag-implicit step): conjugate gradients on `R` preconditioned by the
//! far field `M` itself. Every search direction is kept as `p = M q` with `q` known, so
//! `R p = q + R' p` needs no `M^-1`: one mobility product and one sparse product per iteration.
//!
//! The iteration is CG on `I + M^1/2 R' M^1/2`, whose eigenvalues are 1 for the far field alone (one
//! iteration: `rpy`'s `M x`) and spread from there by the near field's stiffness relative to the far
//! field's friction: close pairs add a few outlying eigenvalues each (up to `~1 / xi` for a squeeze at gap
//! `xi`), which CG takes out one by one; the shift adds `tau / dt`, so below `dt ~ tau` the iterations grow
//! like `sqrt(tau / dt)`. Fast Stokesian Dynamics (Fiore & Swan, J. Fluid Mech. 878, 544, 2019) solves the
//! same `R` as a saddle-point system; here `M` is applied exactly and cheaply, so preconditioning by it is
//! simpler and needed fewer iterations (18 against 150 for MINRES on the saddle-point system with the
//! block-diagonal preconditioner `diag(M_self, 1/M_self + R_nf)`, 120 spheres at volume fraction 0.2).

use super::{dot, lock, MatrixFree, Paired, MAX_ITERATIONS};

impl MatrixFree {
    /// `x <- (M^-1 + R_nf + M_m / dt)^-1 x` with `shift = Some((M_m, dt))` (the diagonal mass), or without
    /// the shift, to a relative residual of the tolerance, or in as many iterations as the solve it is
    /// paired with ([`MatrixFree::pair_solves`]).
    pub(super) fn near_solve(&self, x: &mut [f64], shift: Option<(&[f64], f64)>) {
        let n = x.len();
        let paired = *lock(&self.paired);
        let fixed = match paired {
            Paired::Second(k) => Some(k),
            _ => None,
        };
        let near = lock(self.near.as_ref().expect("a near field"));
        let mut bufs = lock(&self.near_buffers);
        bufs.resize_with(6, Vec::new);
        for b in bufs.iter_mut() {
            b.clear();
            b.resize(n, 0.0);
        }
        let [out, r, z, p, q, ap] = &mut bufs[..] else { unreachable!() };
        r.copy_from_slice(x);
        let target = self.tolerance * dot(r, r).sqrt();
        self.mul(r, z);
        p.copy_from_slice(z);
        q.copy_from_slice(r);
        let mut rho = dot(r, z);
        let (mut steps, mut converged) = (0, fixed.is_none() && dot(r, r).sqrt() <= target);
        while fixed.map_or(!converged && steps < MAX_ITERATIONS, |k| steps < k) {
            steps += 1;
            // R p = M^-1 M q + (R_nf + shift) p
            ap.copy_from_slice(q);
            if let Some((m, dt)) = shift {
                ap.iter_mut().zip(p.iter().zip(m)).for_each(|(a, (p, m))| *a += m / dt * p);
            }
            near.mul_add(p, ap);
            let alpha = rho / dot(p, ap);
            for k in 0..n {
                out[k] += alpha * p[k];
                r[k] -= alpha * ap[k];
            }
            converged = dot(r, r).sqrt() <= target;
            self.mul(r, z);
            let next = dot(r, z);
            let beta = next / rho;
            rho = next;
            for k in 0..n {
                p[k] = z[k] + beta * p[k];
                q[k] = r[k] + beta * q[k];
            }
        }
        x.copy_from_slice(out);
        drop((bufs, near));
        *lock(&self.paired) = match paired {
            Paired::First => Paired::Second(steps),
            _ => Paired::Off,
        };
        self.count(steps, converged || fixed.is_some());
    }
}
