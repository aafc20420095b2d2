//! Writing results: CSV, JSON, atomically.
