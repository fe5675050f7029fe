//! Everything checked of a URDF before rapier3d-urdf sees it, so that no
//! description can panic the loader, reach the engine as NaN or make a
//! robot that is not a rigid body tree: the file (a regular file, bounded
//! in size and nesting), every number ([`values`]), the link and joint tree
//! ([`tree`]) and the masses and inertias ([`inertia`]).

pub mod inertia;
mod tree;
pub mod values;
pub mod xml;

use std::path::Path;

use crate::urdf_rs;
use crate::UrdfError;

/// The text of the URDF file `file`: a regular file of at most
/// [`URDF_BYTES_MAX`](sandsim_law::input::URDF_BYTES_MAX) bytes of UTF-8.
pub(crate) fn read(file: &Path) -> Result<String, UrdfError> {
    let cannot = |message: String| UrdfError::Read {
        file: file.to_path_buf(),
        message,
    };
    let bytes = sandsim_law::input::read_bounded(file, sandsim_law::input::URDF_BYTES_MAX)
        .map_err(|e| cannot(e.to_string()))?;
    sandsim_law::input::utf8(bytes).map_err(cannot)
}

/// The checked description in `text` (read from `file`, which names it in
/// errors): nested at most [`xml::NESTING_MAX`] deep, valid URDF, and every
/// check of this module passed. Mesh references are left as written
/// ([`describe`](crate::describe) resolves them).
///
/// ```
/// let e = sandsim_urdf::validate::parse(
///     r#"<robot name="r"><link name="a"/><joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint></robot>"#,
///     std::path::Path::new("r.urdf"),
/// )
/// .unwrap_err();
/// assert!(e.to_string().ends_with("joint \"j\": its child link \"b\" does not exist (links: a)"));
/// ```
pub fn parse(text: &str, file: &Path) -> Result<urdf_rs::Robot, UrdfError> {
    if let Some(depth) = xml::too_deep(text) {
        return Err(UrdfError::TooDeep {
            file: file.to_path_buf(),
            depth,
        });
    }
    let robot = urdf_rs::read_from_string(text).map_err(|e| UrdfError::Parse {
        file: file.to_path_buf(),
        message: sandsim_law::input::one_line(&e.to_string()),
    })?;
    check(file, &robot)?;
    Ok(robot)
}

/// Checks the parsed description `robot` of `file`: numbers, tree, inertias.
pub(crate) fn check(file: &Path, robot: &urdf_rs::Robot) -> Result<(), UrdfError> {
    values::check(file, robot)?;
    let tree = tree::check(file, robot)?;
    inertia::check(file, robot, &tree)
}
