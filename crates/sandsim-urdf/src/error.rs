//! What can be wrong with a robot description: every variant names the URDF
//! file and the link, joint or pattern at fault.

use std::path::PathBuf;

use sandsim_law::input::shown;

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
    /// Elements nested deeper than [`NESTING_MAX`](crate::validate::xml::NESTING_MAX).
    #[error(
        "{file}: elements nested {depth} deep, more than the {} read",
        crate::validate::xml::NESTING_MAX
    )]
    TooDeep {
        /// The URDF file.
        file: PathBuf,
        /// The depth reached.
        depth: usize,
    },
    /// The URDF file is not valid URDF.
    #[error("{file}: not a valid URDF: {message}")]
    Parse {
        /// The URDF file.
        file: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// A robot without links.
    #[error("{file}: the robot has no links")]
    NoLinks {
        /// The URDF file.
        file: PathBuf,
    },
    /// Two links, or two joints, of one name.
    #[error("{file}: {kind} {} is declared twice", shown(.name))]
    Duplicate {
        /// The URDF file.
        file: PathBuf,
        /// `"link"` or `"joint"`.
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// A joint whose parent or child link does not exist.
    #[error("{file}: joint {}: its {role} link {} does not exist (links: {links})", shown(.joint), shown(.link))]
    UnknownLink {
        /// The URDF file.
        file: PathBuf,
        /// The joint.
        joint: String,
        /// `"parent"` or `"child"`.
        role: &'static str,
        /// The link named.
        link: String,
        /// The robot's link names (cut to a few).
        links: String,
    },
    /// A joint whose parent and child are one link.
    #[error("{file}: joint {} joins link {} to itself", shown(.joint), shown(.link))]
    SelfJoint {
        /// The URDF file.
        file: PathBuf,
        /// The joint.
        joint: String,
        /// The link.
        link: String,
    },
    /// A link that is the child of two joints.
    #[error("{file}: link {} is the child of two joints, {} and {} (a URDF is a tree: one parent each)", shown(.link), shown(.first), shown(.second))]
    TwoParents {
        /// The URDF file.
        file: PathBuf,
        /// The link.
        link: String,
        /// The first joint that has it as child.
        first: String,
        /// The second.
        second: String,
    },
    /// Links in several separate trees.
    #[error("{file}: the links form {count} separate trees, rooted at {roots} (a URDF is one tree: join them with joints)")]
    Roots {
        /// The URDF file.
        file: PathBuf,
        /// How many roots.
        count: usize,
        /// The root links (cut to a few).
        roots: String,
    },
    /// Joints that form a loop.
    #[error("{file}: the joints form a loop through link {} (a URDF is a tree)", shown(.link))]
    Loop {
        /// The URDF file.
        file: PathBuf,
        /// A link on the loop.
        link: String,
    },
    /// A mass or inertia no rigid body has.
    #[error("{file}: link {} inertial: {message}", shown(.link))]
    Inertia {
        /// The URDF file.
        file: PathBuf,
        /// The link.
        link: String,
        /// What is wrong.
        message: String,
    },
    /// A joint that moves no mass.
    #[error("{file}: joint {} moves no mass: every link beyond it is without mass, so its motion has no inertia (give the links beyond it an <inertial>, or make the joint fixed)", shown(.joint))]
    Immovable {
        /// The URDF file.
        file: PathBuf,
        /// The joint.
        joint: String,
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
    #[error("{file}: link {}: mesh {}: not found (looked for {tried})", shown(.link), shown(.uri))]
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
    #[error("{file}: link {}: mesh file {path} does not exist", shown(.link))]
    MeshMissing {
        /// The URDF file.
        file: PathBuf,
        /// The link that references it.
        link: String,
        /// The resolved path.
        path: PathBuf,
    },
    /// A mesh file that cannot be read or used.
    #[error("{file}: link {}: mesh file {path}: {message}", shown(.link))]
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
    #[error("link pattern {}: {message}", shown(.pattern))]
    BadPattern {
        /// The pattern.
        pattern: String,
        /// The regex compiler's message.
        message: String,
    },
    /// A `feet` (or `resolution`) pattern that matches no link.
    #[error("{file}: {what} pattern {} matches no link (links: {links})", shown(.pattern))]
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
    #[error("{file}: foot link {} has no <collision> geometry: the sand would not feel it", shown(.link))]
    FootWithoutCollision {
        /// The URDF file.
        file: PathBuf,
        /// The link.
        link: String,
    },
}
