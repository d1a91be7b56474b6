//! The paper's test task (docs/model.md §8, §11) and the walks the learners score: from the
//! randomised motionless posture, control with the stochastic policy until a fall or a time
//! limit.
//!
//! Trial k draws everything from ChaCha8 seeded with the run's seed on stream k, so the
//! counts do not depend on how trials are spread over threads.
//!
//! [`test_task`] holds the test task and its tally, [`push`] the pushes, [`walk`](mod@walk) the
//! learners' walk, [`paper_tables`] the data of the paper's Tables 1–2.

pub mod paper_tables;
pub mod push;
pub mod test_task;
pub mod walk;

pub use paper_tables::{paper_table, PaperTable, CELL_TOLERANCE};
pub(crate) use push::ScheduledPush;
pub use push::{stride_period, Push, MAX_PUSH_MPS, PUSH_EARLIEST_S};
pub use test_task::{
    run_test_task, run_test_tasks, run_test_tasks_observed, run_trial, trial_start, TestSummary,
    TestTally, TestTask, Trial, TrialResult, TEST_VARIANCE,
};
pub use walk::{walk, Walk, WalkEpisode, MIN_WALKING_SPEED};
