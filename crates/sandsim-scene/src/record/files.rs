//! A recording's files: `summary.json` and one CSV per body and per robot,
//! staged in the run's [`Outputs`].

use std::path::PathBuf;

use super::outputs::{Outputs, WriteError};
use super::run::Recording;

/// Longest file stem made of a name, characters (file systems take 255
/// bytes; the stem has a prefix, a suffix and an index to make room for).
pub const STEM_MAX: usize = 64;

/// A file name made of a name's letters, digits, `-` and `_` (others become
/// `_`), cut to [`STEM_MAX`] characters.
pub fn file_stem(name: &str) -> String {
    name.chars()
        .take(STEM_MAX)
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// File stems for `names`, with the index appended where two would clash
/// (and again, until no two do: `a b`, `a_b` and `a_b_1` give `a_b_0`,
/// `a_b_1_1`... never two of one stem).
fn unique_stems<'a>(names: impl Iterator<Item = &'a str>) -> Vec<String> {
    let plain: Vec<String> = names.map(file_stem).collect();
    let mut stems: Vec<String> = Vec::with_capacity(plain.len());
    for (i, stem) in plain.iter().enumerate() {
        let mut candidate = if plain.iter().filter(|s| *s == stem).count() > 1 {
            format!("{stem}_{i}")
        } else {
            stem.clone()
        };
        while stems.contains(&candidate) || (candidate != *stem && plain.contains(&candidate)) {
            candidate = format!("{candidate}_{i}");
        }
        stems.push(candidate);
    }
    stems
}

/// Appends one row of cells in scientific notation to `text` (in place,
/// without a string per cell).
fn push_row(text: &mut String, values: &[f64]) {
    use std::fmt::Write;
    for (k, x) in values.iter().enumerate() {
        if k > 0 {
            text.push(',');
        }
        // Writing to a String cannot fail.
        let _ = write!(text, "{x:e}");
    }
    text.push('\n');
}

/// The body CSV's columns.
const BODY_HEADER: &str = "time_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s,depth_m,fx_n,fy_n,fz_n,tx_n_m,ty_n_m,tz_n_m,force_depth_m\n";

impl Recording {
    /// File stems of the bodies (their names' letters, digits, `-` and `_`;
    /// the index appended where two would clash).
    pub fn body_stems(&self) -> Vec<String> {
        unique_stems(self.bodies.iter().map(|b| b.name.as_str()))
    }

    /// File stems of the robots, likewise.
    pub fn robot_stems(&self) -> Vec<String> {
        unique_stems(self.robots.iter().map(|r| r.name.as_str()))
    }

    /// Body `i`'s samples as CSV (panics if `i` is not a body): time, position, velocity, angular velocity,
    /// depth, force, torque and the depth where the force was evaluated (SI).
    pub fn body_csv(&self, i: usize) -> String {
        let mut text = String::from(BODY_HEADER);
        for s in &self.bodies[i].samples {
            let mut values = vec![s.time];
            values.extend(s.position.iter());
            values.extend(s.velocity.iter());
            values.extend(s.angular_velocity.iter());
            values.push(s.depth);
            values.extend(s.force.iter());
            values.extend(s.torque.iter());
            values.push(s.force_depth);
            push_row(&mut text, &values);
        }
        text
    }

    /// Robot `i`'s samples as CSV (panics if `i` is not a robot): time, base position and each foot's
    /// force and depth (SI).
    pub fn robot_csv(&self, i: usize) -> String {
        let r = &self.robots[i];
        let mut header = vec![
            "time_s".to_string(),
            "base_x_m".into(),
            "base_y_m".into(),
            "base_z_m".into(),
        ];
        for f in &r.feet {
            let l = file_stem(&f.link);
            header.extend([
                format!("{l}_fx_n"),
                format!("{l}_fy_n"),
                format!("{l}_fz_n"),
                format!("{l}_depth_m"),
            ]);
        }
        let mut text = header.join(",") + "\n";
        for s in &r.samples {
            let mut values = vec![s.time, s.base.x, s.base.y, s.base.z];
            for f in &s.feet {
                values.extend([f.force.x, f.force.y, f.force.z, f.depth]);
            }
            push_row(&mut text, &values);
        }
        text
    }

    /// Stages `summary.json` in `out`.
    pub fn write_summary(&self, out: &mut Outputs) -> Result<PathBuf, WriteError> {
        let json = serde_json::to_string_pretty(&self.summary()).map_err(|e| WriteError {
            what: "write",
            path: out.dir().join("summary.json"),
            reason: e.into(),
        })?;
        out.stage("summary.json", json + "\n")
    }

    /// Stages body `i`'s CSV in `out` as `<stem>.csv` (`stem` from
    /// [`Recording::body_stems`]). Panics if `i` is not a body.
    pub fn write_body_csv(
        &self,
        out: &mut Outputs,
        i: usize,
        stem: &str,
    ) -> Result<PathBuf, WriteError> {
        out.stage(&format!("{stem}.csv"), self.body_csv(i))
    }

    /// Stages robot `i`'s CSV in `out` as `robot_<stem>.csv` (`stem` from
    /// [`Recording::robot_stems`]). Panics if `i` is not a robot.
    pub fn write_robot_csv(
        &self,
        out: &mut Outputs,
        i: usize,
        stem: &str,
    ) -> Result<PathBuf, WriteError> {
        out.stage(&format!("robot_{stem}.csv"), self.robot_csv(i))
    }
}

#[cfg(test)]
mod tests {
    use super::unique_stems;

    #[test]
    fn stems_never_clash() {
        let names = ["a b", "a_b", "a_b_1", "c"];
        let stems = unique_stems(names.into_iter());
        let mut sorted = stems.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), names.len(), "{stems:?}");
        assert_eq!(stems[3], "c");
    }
}
