//! What can be wrong with a robot description: every variant names the URDF
//! file and the link, joint or pattern at fault.

use std::path::PathBuf;

/// What is wrong with a robot description.
#[derive(Debug, thiserror::Error)]
pub enum UrdfError {
    /// The URDF file cannot be read.
    #[error("{file}: cannot read: {message}")]
    Read {
        /// The URDF file.
        file: PathBuf,
        /// Why.
        message: String,
    },
    /// The URDF file is not valid URDF.
    #[error("{file}: not a valid URDF: {message}")]
    Parse {
        /// The URDF file.
        file: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// A number of the description is not finite, or a size is not positive.
    #[error("{file}: {place}: {message}")]
    BadValue {
        /// The URDF file.
        file: PathBuf,
        /// Where, e.g. `link "foot" collision[0] origin`.
        place: String,
        /// What is wrong.
        message: String,
    },
    /// A `package://` mesh whose package is in none of the package folders.
    #[error("{file}: link {link:?}: mesh {uri:?}: not found (looked for {tried})")]
    PackageNotFound {
        /// The URDF file.
        file: PathBuf,
        /// The link that references it.
        link: String,
        /// The reference as written.
        uri: String,
        /// The paths tried, comma-separated.
        tried: String,
    },
    /// A mesh file that does not exist.
    #[error("{file}: link {link:?}: mesh file {path} does not exist")]
    MeshMissing {
        /// The URDF file.
        file: PathBuf,
        /// The link that references it.
        link: String,
        /// The resolved path.
        path: PathBuf,
    },
    /// A mesh file that cannot be read or used.
    #[error("{file}: link {link:?}: mesh file {path}: {message}")]
    MeshUnreadable {
        /// The URDF file.
        file: PathBuf,
        /// The link that references it.
        link: String,
        /// The resolved path.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// A `feet` or `resolution` pattern that is not a valid regular expression.
    #[error("link pattern {pattern:?}: {message}")]
    BadPattern {
        /// The pattern.
        pattern: String,
        /// The regex compiler's message.
        message: String,
    },
    /// A `feet` (or `resolution`) pattern that matches no link.
    #[error("{file}: {what} pattern {pattern:?} matches no link (links: {links})")]
    NoMatch {
        /// The URDF file.
        file: PathBuf,
        /// Which list the pattern is from: `feet` or `resolution`.
        what: &'static str,
        /// The pattern.
        pattern: String,
        /// The robot's link names, comma-separated.
        links: String,
    },
    /// A foot link without collision geometry.
    #[error("{file}: foot link {link:?} has no <collision> geometry: the sand would not feel it")]
    FootWithoutCollision {
        /// The URDF file.
        file: PathBuf,
        /// The link.
        link: String,
    },
}
