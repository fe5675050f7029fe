//! The medium never adds energy at any speed a scene accepts: a sphere, a
//! flat-bottomed cylinder and a tilted, tumbling box shot into the sand with
//! all three effects at 100 m/s to the scene's 1e4 m/s limit lose mechanical
//! energy (kinetic plus gravitational) at every step and stop in the sand. Before rapier's 400 m/s cap was switched off, the plugin
//! predicted a body's step at its own speed while rapier moved it at 400
//! m/s: the sphere left the sand upwards at 6.2 m/s after entering at
//! 700 m/s, at 157 m/s after 1 000 m/s.
use sandsim_law::Effect;
use sandsim_scene::model::{Body, ShapeKind as Shape, Vec3};
use sandsim_scene::{Observer, ObserverError, Sim};

/// Per body, the largest rise of its mechanical energy in a step beyond the
/// step's f32 rounding (J), and its energy at the last step (J).
struct Energy {
    last: Vec<f64>,
    rise: Vec<f64>,
}

fn energies(sim: &Sim) -> Vec<f64> {
    let (dt, gravity) = (sim.timestep() as f32, sim.world().gravity);
    sim.bodies()
        .iter()
        .map(|b| {
            let body = &sim.world().bodies[b.handle];
            (body.kinetic_energy() + body.gravitational_potential_energy(dt, gravity)) as f64
        })
        .collect()
}

impl Observer for Energy {
    fn start(&mut self, sim: &mut Sim) -> Result<(), ObserverError> {
        self.last = energies(sim);
        self.rise = vec![f64::NEG_INFINITY; self.last.len()];
        Ok(())
    }

    fn after_step(&mut self, sim: &mut Sim) -> Result<(), ObserverError> {
        let now = energies(sim);
        for (i, e) in now.iter().enumerate() {
            // rapier's energies are f32: a step's rounding is within 1e-6 of
            // the energy then (f32's 6e-8, a few operations), or 1e-6 J (a
            // micrometre of a 0.1 kg body's weight) where it is near zero.
            let rounding = 1e-6 * e.abs().max(self.last[i].abs()) + 1e-6;
            self.rise[i] = self.rise[i].max(e - self.last[i] - rounding);
        }
        self.last = now;
        Ok(())
    }
}

fn shot(name: &str, shape: Shape, speed: f64) -> Body {
    let mut body = Body::new(name, shape);
    body.mass = Some(0.07);
    body.radius = Some(0.0127);
    body.velocity = Vec3([0.0, 0.0, -speed]);
    body
}

/// The drop world with all three effects and, shot in at `speed` (m/s,
/// straight down), a sphere and a cylinder 10 cm apart, or (`tumbling_box`)
/// a tilted box alone, also moving sideways at 0.3 of it: asserts each
/// body's largest rise of energy in a step against its f32 rounding, its
/// final speed and depth.
fn shoot(speed: f64, tumbling_box: bool) {
    let mut scene =
        sandsim_scene::load(sandsim_acceptance::repo().join("worlds/drop.toml")).unwrap();
    scene.simulation.duration = 0.5;
    scene.medium.effects = vec![
        Effect::QuasiStatic,
        Effect::InertialDrag,
        Effect::TangentialFriction,
    ];
    scene.medium.wall_friction = 0.3;
    let mut bodies = Vec::new();
    if !tumbling_box {
        let mut sphere = shot("sphere", Shape::Sphere, speed);
        sphere.position = Vec3([0.0, 0.0, 0.02]);
        let mut cylinder = shot("cylinder", Shape::Cylinder, speed);
        cylinder.height = Some(0.0254);
        cylinder.mass = Some(0.2);
        cylinder.position = Vec3([0.1, 0.0, 0.0327]);
        bodies.extend([sphere, cylinder]);
    }
    if tumbling_box {
        let mut boxed = shot("box", Shape::Box, speed);
        boxed.radius = None;
        boxed.size = Some(Vec3([0.03, 0.02, 0.01]));
        boxed.position = Vec3([0.2, 0.0, 0.02]);
        boxed.orientation_rpy_deg = Vec3([20.0, 30.0, 0.0]);
        boxed.velocity = Vec3([0.3 * speed, 0.0, -speed]);
        bodies.push(boxed);
    }
    scene.bodies = bodies;
    let mut sim = Sim::build(&scene).unwrap();
    let mut energy = Energy {
        last: vec![],
        rise: vec![],
    };
    let mut recorder = sandsim_scene::Recorder::new(&sim);
    sim.run(&mut [&mut recorder, &mut energy]).unwrap();
    let run = recorder.finish(&sim);
    for (i, b) in run.bodies.iter().enumerate() {
        assert!(
            energy.rise[i] <= 0.0,
            "{speed} m/s, {}: energy rose by {} J beyond its rounding in a step",
            b.name,
            energy.rise[i]
        );
        // Stopped in the sand (a tilted box may settle by turning a little:
        // its lowest point is not its deepest; its energy still fell).
        assert!(
            b.final_velocity.norm() < 1e-9,
            "{speed} m/s, {}: {:?}",
            b.name,
            b.final_velocity
        );
        assert!(
            b.final_depth > 0.0,
            "{speed} m/s, {}: ended at depth {}",
            b.name,
            b.final_depth
        );
    }
}

#[test]
fn a_sphere_a_cylinder_and_a_tumbling_box_never_gain_energy_up_to_1e4_m_s() {
    // The sphere and cylinder fall straight down 10 cm apart and never meet;
    // the box, moving sideways, is shot alone: the test is of the medium,
    // not of rapier's contacts between bodies (shot in with the others at
    // 1 000 m/s, the box hit the cylinder and gained 1.2 J of spin in one
    // step from rapier's recovery of their penetration).
    for speed in [100.0, 400.0, 700.0, 1000.0, 3000.0, 1e4] {
        shoot(speed, false);
        shoot(speed, true);
    }
}
