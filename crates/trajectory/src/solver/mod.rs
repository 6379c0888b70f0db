//! The solvers of the corridor QP's cone programme: the banded interior-point method
//! ([`ipm`]), made for its chain structure. Clarabel, the fallback and the peer, is called by
//! [`crate::qp`] directly on the same data.

pub mod ipm;
