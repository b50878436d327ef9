//! The one error type: every variant names the file, and the prim where there is one.

use std::path::PathBuf;

/// Why a USD file could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum CurvesError {
    /// The file could not be read or written at all.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the OS said.
        source: std::io::Error,
    },
    /// The extension names no USD format.
    #[error("{file}: not a USD file name (expected .usda, .usdc, .usd or .usdz, found {ext:?})")]
    Extension {
        /// The file.
        file: String,
        /// The extension found.
        ext: String,
    },
    /// openusd could not open or compose the stage: not USD, truncated, malformed.
    #[error("{file}: not a readable USD stage: {message}")]
    Open {
        /// The file.
        file: String,
        /// openusd's explanation, with its causes.
        message: String,
    },
    /// openusd panicked on the file (caught, so the caller keeps running).
    #[error("{file}: the USD reader (openusd) panicked on this file: {message}")]
    Panicked {
        /// The file.
        file: String,
        /// The panic's message.
        message: String,
    },
    /// openusd failed while reading one prim's data.
    #[error("{file}: {prim}: {message}")]
    Usd {
        /// The file.
        file: String,
        /// The prim.
        prim: String,
        /// openusd's explanation.
        message: String,
    },
    /// The stage holds no BasisCurves prim.
    #[error("no BasisCurves prims in {file}")]
    NoCurves {
        /// The file.
        file: String,
    },
    /// A curves prim of a kind this crate does not evaluate (NurbsCurves, HermiteCurves).
    #[error("{file}: {prim}: {type_name} prims are not supported (only BasisCurves)")]
    UnsupportedPrim {
        /// The file.
        file: String,
        /// The prim.
        prim: String,
        /// Its type.
        type_name: String,
    },
    /// A `type`, `basis` or `wrap` token this crate does not evaluate (`hermite`, a typo).
    #[error("{file}: {prim}: {attr} {token:?} is not supported ({supported})")]
    UnsupportedToken {
        /// The file.
        file: String,
        /// The prim.
        prim: String,
        /// The attribute (`type`, `basis`, `wrap`).
        attr: &'static str,
        /// The token found.
        token: String,
        /// The tokens that are.
        supported: &'static str,
    },
    /// A required attribute is absent (or blocked).
    #[error("{file}: {prim}: no {attr}")]
    Missing {
        /// The file.
        file: String,
        /// The prim.
        prim: String,
        /// The attribute.
        attr: &'static str,
    },
    /// A required attribute holds a value of the wrong type.
    #[error("{file}: {prim}: {attr} should be {expected}, found {found}")]
    WrongType {
        /// The file.
        file: String,
        /// The prim.
        prim: String,
        /// The attribute.
        attr: &'static str,
        /// The type wanted.
        expected: &'static str,
        /// The value's kind found.
        found: String,
    },
    /// A curve has a negative or zero vertex count.
    #[error("{file}: {prim}: curve {curve} has {count} points")]
    BadCount {
        /// The file.
        file: String,
        /// The prim.
        prim: String,
        /// The curve's index in the prim.
        curve: usize,
        /// Its `curveVertexCounts` entry.
        count: i64,
    },
    /// `curveVertexCounts` does not sum to the number of points.
    #[error("{file}: {prim}: curveVertexCounts sum to {sum} but there are {points} points")]
    CountMismatch {
        /// The file.
        file: String,
        /// The prim.
        prim: String,
        /// The counts' sum.
        sum: u64,
        /// `points`' length.
        points: usize,
    },
    /// A curve's vertex count does not fit its basis and wrap.
    #[error("{file}: {prim}: curve {curve} has {count} points; {rule}")]
    BadCurveLength {
        /// The file.
        file: String,
        /// The prim.
        prim: String,
        /// The curve's index in the prim.
        curve: usize,
        /// Its vertex count.
        count: usize,
        /// The rule it breaks ("cubic bezier nonperiodic needs 3n + 1 >= 4 points").
        rule: &'static str,
    },
    /// A curve longer than [`ReadOptions::max_points_per_curve`](crate::ReadOptions).
    #[error("{file}: {prim}: curve {curve} has {count} points, over the limit of {max} a curve")]
    CurveTooLong {
        /// The file.
        file: String,
        /// The prim.
        prim: String,
        /// The curve's index in the prim.
        curve: usize,
        /// Its vertex count.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// More points in the file than [`ReadOptions::max_points`](crate::ReadOptions).
    #[error("{file}: {prim}: {total} points so far, over the limit of {max}")]
    TooManyPoints {
        /// The file.
        file: String,
        /// The prim that crossed the limit.
        prim: String,
        /// Points counted up to and including that prim.
        total: u64,
        /// The limit.
        max: usize,
    },
    /// A [`HairSet`](crate::HairSet) or [`WriteOptions`](crate::WriteOptions) that cannot be
    /// written as asked.
    #[error("{}: cannot write: {message}", path.display())]
    Invalid {
        /// The file that was to be written.
        path: PathBuf,
        /// What is wrong ("hair 3: 5 widths for 6 points").
        message: String,
    },
    /// openusd's writer failed.
    #[error("{}: writing USD failed: {message}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// openusd's explanation.
        message: String,
    },
}
