//! The data of the paper's Tables 1 and 2, and how our counts are compared with them.

use crate::actor::ThetaPreset;

/// One of the paper's Tables 1 and 2: θ_HT against a learned θ on three terrains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperTable {
    pub number: u8,
    pub learned: ThetaPreset,
    /// (terrain name, slope in degrees, paper's successes for θ_HT, for the learned θ).
    pub rows: [(&'static str, f64, u32, u32); 3],
}

/// How far from the paper's a success count may be and still count as reproduced: ±10 of 100
/// trials (issue 3's goal for Tables 1 and 2).
pub const CELL_TOLERANCE: u32 = 10;

impl PaperTable {
    /// Our successes in the layout [`Self::cells_within_tolerance`] takes: per row of `rows`,
    /// θ_HT's and then the learned θ's, each `run(the row's slope in degrees, θ)`. The first
    /// error stops it.
    pub fn successes<E>(
        &self,
        mut run: impl FnMut(f64, ThetaPreset) -> std::result::Result<u32, E>,
    ) -> std::result::Result<[[u32; 2]; 3], E> {
        self.successes_by_row(|slope, [ht, learned]| Ok([run(slope, ht)?, run(slope, learned)?]))
    }

    /// [`Self::successes`] a row at a time: `run(the row's slope in degrees, [θ_HT, the
    /// learned θ])` gives both cells of the row (for [`super::run_test_tasks`], which runs them in
    /// one batch). The first error stops it.
    pub fn successes_by_row<E>(
        &self,
        mut run: impl FnMut(f64, [ThetaPreset; 2]) -> std::result::Result<[u32; 2], E>,
    ) -> std::result::Result<[[u32; 2]; 3], E> {
        let mut ours = [[0; 2]; 3];
        for (&(_, slope, _, _), row) in self.rows.iter().zip(&mut ours) {
            *row = run(slope, [ThetaPreset::Ht, self.learned])?;
        }
        Ok(ours)
    }

    /// Cells of `ours` (successes of θ_HT and of the learned θ per row, in `rows`' order, each
    /// of `trials`) within `CELL_TOLERANCE` of the paper's, of six. The paper ran 100 trials;
    /// other counts are compared per 100 (|ours·100 − paper·trials| ≤ 10·trials, exactly).
    pub fn cells_within_tolerance(&self, ours: &[[u32; 2]; 3], trials: u32) -> usize {
        let trials = u64::from(trials);
        self.rows
            .iter()
            .zip(ours)
            .flat_map(|(&(_, _, paper_ht, paper_learned), ours)| {
                [(paper_ht, ours[0]), (paper_learned, ours[1])]
            })
            .filter(|&(paper, ours)| {
                (u64::from(ours) * 100).abs_diff(u64::from(paper) * trials)
                    <= u64::from(CELL_TOLERANCE) * trials
            })
            .count()
    }
}

/// Table 1 (θ_RL^flat, ±2.9°) or Table 2 (θ_RL^slope, ±5.7°) of the paper.
pub fn paper_table(number: u8) -> Option<PaperTable> {
    match number {
        1 => Some(PaperTable {
            number,
            learned: ThetaPreset::RlFlat,
            rows: [
                ("flat", 0.0, 94, 96),
                ("up-slope 2.9°", 2.9, 17, 44),
                ("down-slope 2.9°", -2.9, 95, 95),
            ],
        }),
        2 => Some(PaperTable {
            number,
            learned: ThetaPreset::RlSlope,
            rows: [
                ("flat", 0.0, 96, 96),
                ("up-slope 5.7°", 5.7, 13, 41),
                ("down-slope 5.7°", -5.7, 41, 98),
            ],
        }),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's own counts, with `shift` added to the cells named by `(row, column)`.
    fn paper_counts_shifted(
        table: &PaperTable,
        cells: &[(usize, usize)],
        shift: i64,
    ) -> [[u32; 2]; 3] {
        let mut counts = table.rows.map(|(_, _, ht, learned)| [ht, learned]);
        for &(row, column) in cells {
            counts[row][column] = (i64::from(counts[row][column]) + shift) as u32;
        }
        counts
    }

    /// Each cell is run with its row's slope and its column's θ, in `rows`' order.
    #[test]
    fn successes_run_each_rows_slope_for_theta_ht_then_the_learned_theta() {
        let table = paper_table(2).unwrap();
        let mut calls = Vec::new();
        let ours = table
            .successes(|slope, preset| {
                calls.push((slope, preset));
                Ok::<_, ()>(calls.len() as u32)
            })
            .unwrap();
        assert_eq!(ours, [[1, 2], [3, 4], [5, 6]]);
        let learned = ThetaPreset::RlSlope;
        assert_eq!(
            calls,
            [
                (0.0, ThetaPreset::Ht),
                (0.0, learned),
                (5.7, ThetaPreset::Ht),
                (5.7, learned),
                (-5.7, ThetaPreset::Ht),
                (-5.7, learned)
            ]
        );
        // The first error is returned, and no cell runs after it.
        let mut runs = 0;
        let failed = table.successes(|slope, _| {
            runs += 1;
            if slope > 0.0 {
                Err("up-slope")
            } else {
                Ok(0)
            }
        });
        assert_eq!(failed, Err("up-slope"));
        assert_eq!(runs, 3);
    }

    #[test]
    fn cells_within_tolerance_counts_each_cell_against_its_own_paper_value() {
        for n in [1, 2] {
            let table = paper_table(n).unwrap();
            let exact = paper_counts_shifted(&table, &[], 0);
            assert_eq!(table.cells_within_tolerance(&exact, 100), 6);
            // ±10 is still within, ±11 is not, whichever cell and side.
            for row in 0..3 {
                for column in 0..2 {
                    let edge = paper_counts_shifted(&table, &[(row, column)], -10);
                    assert_eq!(
                        table.cells_within_tolerance(&edge, 100),
                        6,
                        "table {n} ({row}, {column}) −10"
                    );
                    let off = paper_counts_shifted(&table, &[(row, column)], -11);
                    assert_eq!(
                        table.cells_within_tolerance(&off, 100),
                        5,
                        "table {n} ({row}, {column}) −11"
                    );
                }
            }
        }
        // Table 1's paper up-slope pair (17, 44) read as θ_HT 44 and learned 17: both off.
        let table = paper_table(1).unwrap();
        assert_eq!(
            table.cells_within_tolerance(&[[94, 96], [44, 17], [95, 95]], 100),
            4
        );
        // Upward shifts count the same as downward ones.
        let up = paper_counts_shifted(&table, &[(1, 0), (1, 1)], 11);
        assert_eq!(table.cells_within_tolerance(&up, 100), 4);
        // Of 20 trials, compared per 100: 19 is 95, 3 is 15 (17 ± 10), 7 is 35 (44 ± 10); 1 is 5
        // and 6 is 30, both off.
        assert_eq!(
            table.cells_within_tolerance(&[[19, 19], [3, 7], [19, 19]], 20),
            6
        );
        assert_eq!(
            table.cells_within_tolerance(&[[19, 19], [1, 6], [19, 19]], 20),
            4
        );
    }
}
