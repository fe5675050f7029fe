//! The links and joints of a URDF form one tree: names unique, every joint
//! between two distinct links that exist, every link the child of at most
//! one joint, one root, no loop. rapier3d-urdf assumes all of it (an unknown
//! link panics it).

use std::collections::HashMap;
use std::path::Path;

use crate::urdf_rs;
use crate::UrdfError;

/// The checked tree: for each link, the joints whose parent it is.
pub(crate) struct Tree {
    /// `children[link]`: indices of the joints whose parent is `link`.
    pub children: Vec<Vec<usize>>,
    /// `child[joint]`: the index of the joint's child link.
    pub child: Vec<usize>,
    /// The root link's index.
    pub root: usize,
}

/// Checks the link and joint graph of `robot` (read from `file`).
pub(crate) fn check(file: &Path, robot: &urdf_rs::Robot) -> Result<Tree, UrdfError> {
    let file = file.to_path_buf();
    if robot.links.is_empty() {
        return Err(UrdfError::NoLinks { file });
    }
    let mut index = HashMap::new();
    for (i, link) in robot.links.iter().enumerate() {
        if index.insert(link.name.as_str(), i).is_some() {
            return Err(UrdfError::Duplicate {
                file,
                kind: "link",
                name: link.name.clone(),
            });
        }
    }
    let mut joint_names = HashMap::new();
    for joint in &robot.joints {
        if joint_names.insert(joint.name.as_str(), ()).is_some() {
            return Err(UrdfError::Duplicate {
                file,
                kind: "joint",
                name: joint.name.clone(),
            });
        }
    }
    let n = robot.links.len();
    let mut children = vec![Vec::new(); n];
    let mut parent_joint: Vec<Option<usize>> = vec![None; n];
    let mut child = Vec::with_capacity(robot.joints.len());
    for (j, joint) in robot.joints.iter().enumerate() {
        let find = |role: &'static str, link: &str| {
            index
                .get(link)
                .copied()
                .ok_or_else(|| UrdfError::UnknownLink {
                    file: file.clone(),
                    joint: joint.name.clone(),
                    role,
                    link: link.to_string(),
                    links: sandsim_law::input::listed(robot.links.iter().map(|l| l.name.as_str())),
                })
        };
        let p = find("parent", &joint.parent.link)?;
        let c = find("child", &joint.child.link)?;
        if p == c {
            return Err(UrdfError::SelfJoint {
                file,
                joint: joint.name.clone(),
                link: joint.child.link.clone(),
            });
        }
        if let Some(first) = parent_joint[c] {
            return Err(UrdfError::TwoParents {
                file,
                link: joint.child.link.clone(),
                first: robot.joints[first].name.clone(),
                second: joint.name.clone(),
            });
        }
        parent_joint[c] = Some(j);
        children[p].push(j);
        child.push(c);
    }
    let roots: Vec<usize> = (0..n).filter(|&l| parent_joint[l].is_none()).collect();
    if roots.len() > 1 {
        return Err(UrdfError::Roots {
            file,
            count: roots.len(),
            roots: sandsim_law::input::listed(roots.iter().map(|&l| robot.links[l].name.as_str())),
        });
    }
    // Every link reached from the root; with one parent each, a link not
    // reached lies on a loop (and with no root, every link does).
    let mut reached = vec![false; n];
    let mut stack = roots.clone();
    while let Some(l) = stack.pop() {
        reached[l] = true;
        stack.extend(children[l].iter().map(|&j| child[j]));
    }
    if let Some(mut l) = (0..n).find(|&l| !reached[l]) {
        // n steps up from a link off the root's tree end on the loop.
        for _ in 0..n {
            l = parent_joint[l].map_or(l, |j| index[robot.joints[j].parent.link.as_str()]);
        }
        return Err(UrdfError::Loop {
            file,
            link: robot.links[l].name.clone(),
        });
    }
    Ok(Tree {
        children,
        child,
        root: roots.first().copied().unwrap_or(0),
    })
}
