//! `[[robots]]`: robots from URDF files, their feet in the sand, their servos
//! and built-in controller.

use std::collections::BTreeMap;
use std::path::PathBuf;

use sandsim_urdf::JointModel;
use sandsim_urdf::actuators::Gains;
use sandsim_urdf::gait::Gait;
use serde::Deserialize;

use super::Vec3;

/// Default servo gains: stiffness N m/rad (N/m), damping N m s/rad (N s/m).
pub const DEFAULT_GAINS: Gains = Gains {
    stiffness: 20.0,
    damping: 0.5,
};

/// A robot.
///
/// ```toml
/// [[robots]]
/// name = "hexapod"                          # default: the URDF's robot name
/// urdf = "robots/hexapod/hexapod.urdf"      # found from the scene's folder up
/// position = [0.0, 0.0, 0.16]               # m, world position of the root link
/// orientation_rpy_deg = [0.0, 0.0, 0.0]
/// fixed = false                             # true: the root link is fixed in the world
/// feet = ["leg_.*"]                         # links that touch the sand (regexes)
/// resolution = 0.004                        # m, facet edge of the feet's primitives
/// link_resolution = [{ links = "leg_l.*", edge = 0.003 }]
/// gains = { stiffness = 20.0, damping = 0.5 }   # N m/rad, N m s/rad (N/m, N s/m)
/// armature = 0.005                          # kg m^2 (kg): the motors' rotors, every actuated joint
/// coupling = "multibody"                    # multibody | links (see `Coupling`; default multibody, links with impulse joints)
/// joints = "multibody"                      # multibody | impulse (see `JointModel`)
/// [robots.controller]
/// type = "tripod"                           # hold | tripod | trot | burrow | velocity
/// start = 0.5                               # s: stand until then
/// tripod_a = ["hip_lf", "hip_rm", "hip_lh"]
/// tripod_b = ["hip_rf", "hip_lm", "hip_rh"]
/// ```
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Robot {
    /// Unique name among the robots (default: the URDF's robot name).
    #[serde(default)]
    pub name: Option<String>,
    /// The URDF file, looked for from the scene file's folder and each folder above it.
    pub urdf: PathBuf,
    /// World position of the root link's origin, m.
    #[serde(default)]
    pub position: Vec3,
    /// Roll, pitch, yaw of the root link, degrees (fixed axes).
    #[serde(default)]
    pub orientation_rpy_deg: Vec3,
    /// Whether the root link is fixed in the world.
    #[serde(default)]
    pub fixed: bool,
    /// Link-name patterns (regular expressions matched against whole names)
    /// of the links that interact with the sand.
    pub feet: Vec<String>,
    /// Facet edge of the feet's collision primitives, m (default 1/50 of each
    /// primitive's size).
    #[serde(default)]
    pub resolution: Option<f64>,
    /// Facet edges for some links, the first matching pattern winning.
    #[serde(default)]
    pub link_resolution: Vec<LinkResolution>,
    /// Servo gains of every actuated joint (default [`DEFAULT_GAINS`]).
    #[serde(default = "default_gains")]
    pub gains: Gains,
    /// The reflected inertia of the motors' rotors (default none, as in the
    /// URDF): see [`Armature`].
    #[serde(default)]
    pub armature: Option<Armature>,
    /// How the sand holds the feet; `None` (the key left out) is the
    /// default of the joints: see [`Robot::effective_coupling`].
    #[serde(default)]
    pub coupling: Option<Coupling>,
    /// How rapier simulates the joints (default [`JointModel::Multibody`]);
    /// `coupling = "multibody"` needs the multibody.
    #[serde(default)]
    pub joints: JointModel,
    /// The built-in controller (default: hold every joint from the start).
    #[serde(default)]
    pub controller: ControllerSpec,
}

/// How the sand's hold on a robot's feet is judged (scene key `coupling`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Coupling {
    /// Each foot by itself, with its own mass and the constraint wrench of
    /// the last step. Robust; its error is first order in the time step with
    /// a large constant (the hexapod's distance 11 % off at 1 ms). Two feet
    /// that the sand holds at once with a servo pushing them apart can be
    /// carried up by it (the burrower on RFT past its stall, docs/rft.md).
    /// The default with impulse joints, whose robots have no joint-space
    /// mass matrix to hold their feet together with.
    Links,
    /// All feet of the robot together, each with the mobility the whole
    /// robot gives it (`sandsim_rapier::GranularForces::couple_multibody`,
    /// `docs/plugin.md`): with each foot's law asked again at its end-of-step
    /// twist (`leading_rounds`), every figure of the three robot worlds
    /// within tolerance at 1 ms under either law (`docs/convergence/`).
    Multibody,
}

/// The armature of a robot's actuated joints (scene key `armature`): the
/// inertia of each motor's rotor as its joint feels it through the gearbox
/// (`N^2` times the rotor's own for a reduction `N`), kg m^2 for a turning
/// joint, kg for a slide, added to the joint's diagonal of the multibody's
/// mass matrix (MuJoCo's `armature`; rapier's `Multibody::armature`). URDF
/// has no such field. Multibody joints only.
///
/// ```toml
/// armature = 0.005                              # every actuated joint
/// armature = { knee_lf = 0.005, hip_lf = 0.01 } # these joints (URDF names)
/// ```
#[derive(Clone, Debug, PartialEq)]
pub enum Armature {
    /// The same for every actuated joint.
    Every(f64),
    /// Per joint, by URDF joint name; the others have none.
    Joints(BTreeMap<String, f64>),
}

impl<'de> Deserialize<'de> for Armature {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visit;
        impl<'de> serde::de::Visitor<'de> for Visit {
            type Value = Armature;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(
                    "a number (kg m^2, every actuated joint) or a table of joint names to numbers",
                )
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Armature, E> {
                Ok(Armature::Every(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Armature, E> {
                Ok(Armature::Every(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Armature, E> {
                Ok(Armature::Every(v as f64))
            }
            fn visit_map<M: serde::de::MapAccess<'de>>(
                self,
                mut m: M,
            ) -> Result<Armature, M::Error> {
                let mut joints = BTreeMap::new();
                while let Some((name, value)) = m.next_entry::<String, f64>()? {
                    joints.insert(name, value);
                }
                Ok(Armature::Joints(joints))
            }
        }
        d.deserialize_any(Visit)
    }
}

impl Armature {
    /// The armature of joint `name` (0 where none is given).
    pub fn of(&self, name: &str) -> f64 {
        match self {
            Armature::Every(a) => *a,
            Armature::Joints(joints) => joints.get(name).copied().unwrap_or(0.0),
        }
    }
}

fn default_gains() -> Gains {
    DEFAULT_GAINS
}

/// A facet edge for the links whose whole name matches a pattern.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkResolution {
    /// The link-name pattern (a regular expression).
    pub links: String,
    /// Facet edge, m.
    pub edge: f64,
}

/// `[robots.controller]`: a built-in gait with its joints by URDF name, and
/// when it starts.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct ControllerSpec {
    /// Until this time (s) every joint holds its initial pose (default 0).
    #[serde(default)]
    pub start: f64,
    /// The gait (`type = "hold" | "tripod" | "trot" | "burrow" | "velocity"`).
    #[serde(flatten)]
    pub gait: Gait<String>,
}

impl Default for ControllerSpec {
    fn default() -> Self {
        ControllerSpec {
            start: 0.0,
            gait: Gait::Hold {},
        }
    }
}

impl Robot {
    /// A robot from `urdf` with its `feet` patterns, standing (its joints
    /// held) at the world origin with the default gains.
    pub fn new(urdf: impl Into<PathBuf>, feet: &[&str]) -> Self {
        Robot {
            name: None,
            urdf: urdf.into(),
            position: Vec3::ZERO,
            orientation_rpy_deg: Vec3::ZERO,
            fixed: false,
            feet: feet.iter().map(|f| f.to_string()).collect(),
            resolution: None,
            link_resolution: Vec::new(),
            gains: DEFAULT_GAINS,
            armature: None,
            coupling: None,
            joints: JointModel::Multibody,
            controller: ControllerSpec::default(),
        }
    }

    /// How the sand holds the feet: the scene's `coupling`, or by default
    /// [`Coupling::Multibody`] for a multibody (the feet held together: a
    /// jointed robot's answer then converges with the time step) and
    /// [`Coupling::Links`] with impulse joints.
    pub fn effective_coupling(&self) -> Coupling {
        self.coupling.unwrap_or(match self.joints {
            JointModel::Multibody => Coupling::Multibody,
            JointModel::Impulse => Coupling::Links,
        })
    }
}
