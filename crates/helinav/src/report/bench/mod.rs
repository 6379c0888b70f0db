//! `helinav bench`'s measures and outputs: what one world's run measured ([`measures`]), the
//! tables per grade ([`summary`]) and the figures ([`figures`]).

pub mod figures;
pub mod measures;
pub mod summary;
