//! The channel layout of every dataset: legs in the paper's order FR, HR, FL, HL; joints h1
//! (hip abduction/adduction), h2 (hip flexion/extension), k (knee). Torque channel of leg `l`,
//! joint `j` is column `3·l + j` of the torque matrix.

/// Number of legs.
pub const N_LEGS: usize = 4;
/// Joints per leg.
pub const N_JOINTS: usize = 3;
/// Torque channels (12).
pub const N_TORQUES: usize = N_LEGS * N_JOINTS;

/// Leg names in data order (the paper's).
pub const LEGS: [&str; N_LEGS] = ["FR", "HR", "FL", "HL"];
/// Joint names in data order.
pub const JOINTS: [&str; N_JOINTS] = ["h1", "h2", "k"];

/// The time column.
pub const TIME_COLUMN: &str = "t_s";

/// A leg of the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Leg {
    FR,
    HR,
    FL,
    HL,
}

impl Leg {
    /// All legs in data order.
    pub const ALL: [Leg; N_LEGS] = [Leg::FR, Leg::HR, Leg::FL, Leg::HL];

    /// Index in data order (FR 0, HR 1, FL 2, HL 3).
    pub fn index(self) -> usize {
        self as usize
    }

    /// The paper's name.
    pub fn name(self) -> &'static str {
        LEGS[self.index()]
    }

    /// Parse "FR", "hr", … (case-insensitive).
    pub fn parse(s: &str) -> Option<Leg> {
        Leg::ALL.into_iter().find(|l| l.name().eq_ignore_ascii_case(s))
    }

    /// The torque channels of this leg (h1, h2, k).
    pub fn torque_channels(self) -> [usize; N_JOINTS] {
        let b = N_JOINTS * self.index();
        [b, b + 1, b + 2]
    }
}

/// Torque column name for leg index `leg` and joint index `joint`: `tau_FR_h1`.
pub fn torque_column(leg: usize, joint: usize) -> String {
    format!("tau_{}_{}", LEGS[leg], JOINTS[joint])
}

/// The 12 torque column names in data order.
pub fn torque_columns() -> Vec<String> {
    (0..N_LEGS).flat_map(|l| (0..N_JOINTS).map(move |j| torque_column(l, j))).collect()
}

/// GRF column name of leg index `leg`: `grf_FR`.
pub fn grf_column(leg: usize) -> String {
    format!("grf_{}", LEGS[leg])
}

/// The 4 GRF column names in data order.
pub fn grf_columns() -> Vec<String> {
    (0..N_LEGS).map(grf_column).collect()
}

/// Every required column, in the schema's order: `t_s`, 12 torques, 4 GRFs.
pub fn required_columns() -> Vec<String> {
    let mut v = vec![TIME_COLUMN.to_string()];
    v.extend(torque_columns());
    v.extend(grf_columns());
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schema_order_matches_design() {
        let c = required_columns();
        assert_eq!(c.len(), 17);
        assert_eq!(c[1], "tau_FR_h1");
        assert_eq!(c[6], "tau_HR_k");
        assert_eq!(c[12], "tau_HL_k");
        assert_eq!(c[13], "grf_FR");
        assert_eq!(c[16], "grf_HL");
        assert_eq!(Leg::FL.torque_channels(), [6, 7, 8]);
        assert_eq!(Leg::parse("hl"), Some(Leg::HL));
    }
}
