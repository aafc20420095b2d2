//! Dense rollout of a solution and its independent checks.
