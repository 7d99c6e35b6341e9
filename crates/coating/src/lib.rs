//! Spray coating of tablets (work in progress).
#![warn(missing_docs)]
