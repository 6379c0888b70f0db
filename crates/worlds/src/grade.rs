//! Difficulty grades: what the generator draws at each grade (the table in the crate docs and
//! in docs/navigation.md, "Benchmark"). Every range is `[lo, hi]`, drawn uniformly; counts are
//! inclusive ranges of whole numbers.

use crate::error::WorldError;

/// The hardest grade; grades are `0..=MAX_GRADE`.
pub const MAX_GRADE: u8 = 4;

/// What one grade draws. Lengths in µm, times in s, speeds in µm/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GradeParams {
    /// The grade.
    pub grade: u8,
    /// Number of single static obstacles (circles, rectangles, polygons), inclusive range.
    pub clutter: [u32; 2],
    /// Size of a single obstacle: a circle's radius, half a rectangle's longer side, a
    /// polygon's outer radius.
    pub clutter_size_um: [f64; 2],
    /// Concave groups (touching rectangles forming a U or an L).
    pub concave_groups: u32,
    /// Chance that the first concave group is a U dock with the goal inside it.
    pub goal_in_dock: f64,
    /// Walls across the dish between start and goal, each with one narrow gap.
    pub passages: u32,
    /// Gap width minus twice the inflation radius (the room the planner has in the gap).
    pub passage_slack_um: [f64; 2],
    /// Pop-ups on the oracle's path ahead of the robot.
    pub popups: u32,
    /// Lead time of a pop-up: the time the robot's nose, at cruise speed on the schedule,
    /// needs to reach the pop-up's edge along the oracle path when it appears.
    pub lead_s: [f64; 2],
    /// Pop-up size (a circle's radius, half a square's side).
    pub popup_size_um: [f64; 2],
    /// Second pop-ups, each appearing while the robot avoids one of the first pop-ups.
    pub second_popups: u32,
    /// Lead time of a second pop-up (as [`Self::lead_s`], on the oracle path around the first
    /// pop-ups).
    pub second_lead_s: [f64; 2],
    /// Movers (obstacles at constant velocity crossing or approaching the path).
    pub movers: u32,
    /// Mover speed.
    pub mover_speed_um_s: [f64; 2],
}

/// The grade table (docs/navigation.md, "Benchmark").
const TABLE: [GradeParams; (MAX_GRADE + 1) as usize] = [
    GradeParams {
        grade: 0,
        clutter: [3, 5],
        clutter_size_um: [30.0, 70.0],
        concave_groups: 0,
        goal_in_dock: 0.0,
        passages: 0,
        passage_slack_um: [0.0, 0.0],
        popups: 1,
        lead_s: [6.0, 10.0],
        popup_size_um: [30.0, 45.0],
        second_popups: 0,
        second_lead_s: [0.0, 0.0],
        movers: 0,
        mover_speed_um_s: [0.0, 0.0],
    },
    GradeParams {
        grade: 1,
        clutter: [5, 8],
        clutter_size_um: [30.0, 80.0],
        concave_groups: 1,
        goal_in_dock: 0.25,
        passages: 0,
        passage_slack_um: [0.0, 0.0],
        popups: 1,
        lead_s: [4.0, 7.0],
        popup_size_um: [30.0, 50.0],
        second_popups: 0,
        second_lead_s: [0.0, 0.0],
        movers: 1,
        mover_speed_um_s: [4.0, 8.0],
    },
    GradeParams {
        grade: 2,
        clutter: [7, 10],
        clutter_size_um: [30.0, 90.0],
        concave_groups: 1,
        goal_in_dock: 0.35,
        passages: 1,
        passage_slack_um: [20.0, 35.0],
        popups: 2,
        lead_s: [3.0, 5.0],
        popup_size_um: [30.0, 50.0],
        second_popups: 1,
        second_lead_s: [2.0, 4.0],
        movers: 1,
        mover_speed_um_s: [6.0, 10.0],
    },
    GradeParams {
        grade: 3,
        clutter: [8, 12],
        clutter_size_um: [30.0, 90.0],
        concave_groups: 2,
        goal_in_dock: 0.5,
        passages: 1,
        passage_slack_um: [14.0, 25.0],
        popups: 2,
        lead_s: [2.0, 4.0],
        popup_size_um: [30.0, 55.0],
        second_popups: 1,
        second_lead_s: [1.5, 3.0],
        movers: 2,
        mover_speed_um_s: [8.0, 12.0],
    },
    GradeParams {
        grade: 4,
        clutter: [10, 14],
        clutter_size_um: [30.0, 90.0],
        concave_groups: 2,
        goal_in_dock: 0.5,
        passages: 2,
        passage_slack_um: [10.0, 18.0],
        popups: 2,
        lead_s: [1.5, 3.0],
        popup_size_um: [30.0, 55.0],
        second_popups: 2,
        second_lead_s: [1.5, 3.0],
        movers: 2,
        mover_speed_um_s: [10.0, 16.0],
    },
];

/// The parameters of `grade` (error: no such grade).
pub fn grade_params(grade: u8) -> Result<GradeParams, WorldError> {
    TABLE
        .get(grade as usize)
        .copied()
        .ok_or(WorldError::BadGrade(grade))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grades_get_harder() {
        for g in 1..=MAX_GRADE {
            let (a, b) = (grade_params(g - 1).unwrap(), grade_params(g).unwrap());
            assert_eq!(b.grade, g);
            assert!(b.clutter[0] >= a.clutter[0] && b.clutter[1] >= a.clutter[1]);
            assert!(b.lead_s[0] <= a.lead_s[0] && b.lead_s[1] <= a.lead_s[1]);
            assert!(b.mover_speed_um_s[1] >= a.mover_speed_um_s[1]);
            assert!(b.popups + b.second_popups >= a.popups + a.second_popups);
        }
        assert!(grade_params(MAX_GRADE + 1).is_err());
    }
}
