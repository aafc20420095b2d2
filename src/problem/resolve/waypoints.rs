//! `[grid]`, `[[waypoints]]` and `[[orientation_windows]]`: the time grid the waypoints split
//! into equal segments, the waypoints at their nodes, and the windows between two of them.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use super::super::error::ProblemError;
use super::super::file::WaypointRef;
use super::super::{OrientationWindow, Waypoint};
use super::{Resolver, not_positive};

impl Resolver<'_> {
    /// The number of nodes and the waypoints, waypoint i at node i · nodes_per_segment.
    pub(super) fn waypoints(&self) -> Result<(usize, Vec<Waypoint>), ProblemError> {
        let entries = &self.file.waypoints;
        let n_wp = entries.len();
        if n_wp < 2 {
            return Err(self
                .error("waypoints", format!("needs at least 2 waypoints (got {n_wp})"))
                .with_hint(
                    "add [[waypoints]] tables: the first is reached at the start, the last at the end",
                ));
        }
        let segments = n_wp - 1;
        let nodes_per_segment = self.grid(segments)?;
        let n_nodes = self.check_grid(nodes_per_segment, segments)?;
        let mut waypoints = Vec::with_capacity(n_wp);
        for (i, w) in entries.iter().enumerate() {
            let key = format!("waypoints[{i}]");
            if not_positive(w.tolerance) {
                return Err(self
                    .error(
                        &format!("{key}.tolerance"),
                        format!("must be > 0 (got {})", crate::diagnostic::Num(w.tolerance)),
                    )
                    .with_hint("the allowed distance from the position, in metres, e.g. 0.01"));
            }
            let orientation =
                self.unit_quaternion(&format!("{key}.orientation_wxyz"), w.orientation_wxyz)?;
            waypoints.push(Waypoint {
                name: w.name.clone().unwrap_or_else(|| format!("waypoint{i}")),
                node: i * nodes_per_segment,
                position: Vector3::from(w.position),
                tolerance: w.tolerance,
                orientation,
            });
        }
        Ok((n_nodes, waypoints))
    }

    /// Nodes per segment from `[grid]`, for `segments` segments between the waypoints.
    fn grid(&self, segments: usize) -> Result<usize, ProblemError> {
        let g = &self.file.grid;
        let n_wp = segments + 1;
        match (g.nodes_per_segment, g.nodes) {
            (Some(0), _) => Err(self
                .error("grid.nodes_per_segment", "must be ≥ 1 (got 0)")
                .with_hint("waypoint i sits at node i·nodes_per_segment")),
            (Some(k), None) => Ok(k),
            (Some(k), _) if k > super::sizes::MAX_NODES_PER_SEGMENT => Ok(k),
            (Some(k), Some(n)) if Some(n) == k.checked_mul(segments).map(|m| m + 1) => Ok(k),
            (Some(k), Some(n)) => Err(self
                .error(
                    "grid.nodes",
                    format!(
                        "waypoint count vs nodes mismatch: nodes = {n}, but nodes_per_segment = {k} with {n_wp} waypoints gives {k}·{segments} + 1 = {}",
                        k.saturating_mul(segments).saturating_add(1)
                    ),
                )
                .with_hint(format!(
                    "give only one of the two keys, or set nodes = {}",
                    k.saturating_mul(segments).saturating_add(1)
                ))),
            (None, Some(n)) if n >= 2 && (n - 1) % segments == 0 => Ok((n - 1) / segments),
            (None, Some(n)) => {
                let below = (n.saturating_sub(1) / segments).max(1);
                let above = below.saturating_add(1);
                Err(self
                    .error(
                        "grid.nodes",
                        format!(
                            "waypoint count vs nodes mismatch: {n_wp} waypoints make {segments} segments, so nodes − 1 must be a multiple of {segments} (got nodes = {n})"
                        ),
                    )
                    .with_hint(format!(
                        "use nodes = {} or {}, or give nodes_per_segment instead (nodes = nodes_per_segment·{segments} + 1)",
                        below.saturating_mul(segments).saturating_add(1),
                        above.saturating_mul(segments).saturating_add(1)
                    )))
            }
            (None, None) => Err(self
                .error("grid", "needs nodes_per_segment or nodes")
                .with_hint("e.g. nodes_per_segment = 2: waypoint i sits at node 2i")),
        }
    }

    /// The windows, from waypoint `from`'s node to waypoint `to`'s.
    pub(super) fn orientation_windows(
        &self,
        waypoints: &[Waypoint],
    ) -> Result<Vec<OrientationWindow>, ProblemError> {
        let mut windows = Vec::with_capacity(self.file.orientation_windows.len());
        for (k, w) in self.file.orientation_windows.iter().enumerate() {
            let key = format!("orientation_windows[{k}]");
            let from = self.waypoint_index(&format!("{key}.from"), &w.from, waypoints)?;
            let to = self.waypoint_index(&format!("{key}.to"), &w.to, waypoints)?;
            if from >= to {
                return Err(self
                    .error(
                        &format!("{key}.to"),
                        format!(
                            "must come after from (from = waypoint {from}, to = waypoint {to})"
                        ),
                    )
                    .with_hint("a window spans from an earlier waypoint to a later one"));
            }
            if !(w.max_angle_deg > 0.0 && w.max_angle_deg <= 180.0) {
                return Err(self.error(
                    &format!("{key}.max_angle_deg"),
                    format!(
                        "must be in (0, 180] degrees (got {})",
                        crate::diagnostic::Num(w.max_angle_deg)
                    ),
                )
                .with_hint("the largest angle from the target orientation in degrees, above 0 (0 leaves no freedom), e.g. 10; 180 allows any"));
            }
            let target = match w.target_wxyz {
                Some(q) => self.unit_quaternion(&format!("{key}.target_wxyz"), q)?,
                None => waypoints[from].orientation,
            };
            windows.push(OrientationWindow {
                name: w.name.clone().unwrap_or_else(|| format!("window{k}")),
                start: waypoints[from].node,
                end: waypoints[to].node,
                target,
                max_angle: w.max_angle_deg.to_radians(),
            });
        }
        Ok(windows)
    }

    /// `[w, x, y, z]`, normalised; zero is refused.
    pub(super) fn unit_quaternion(
        &self,
        key: &str,
        [w, x, y, z]: [f64; 4],
    ) -> Result<UnitQuaternion<f64>, ProblemError> {
        let q = Quaternion::new(w, x, y, z);
        if q.norm().is_nan() || q.norm() <= 1e-9 {
            return Err(self.error(key, "quaternion of zero norm").with_hint(
                "give w, x, y, z of a rotation, e.g. [1.0, 0.0, 0.0, 0.0] for none (it is normalised)",
            ));
        }
        Ok(UnitQuaternion::from_quaternion(q))
    }

    /// A waypoint by 0-based index or by unique name.
    fn waypoint_index(
        &self,
        key: &str,
        r: &WaypointRef,
        waypoints: &[Waypoint],
    ) -> Result<usize, ProblemError> {
        let n = waypoints.len();
        let name = match r {
            WaypointRef::Index(i) if *i < n => return Ok(*i),
            WaypointRef::Index(i) => {
                return Err(self
                    .error(
                        key,
                        format!(
                            "waypoint {i} out of range: there are {n} waypoints (0 to {})",
                            n - 1
                        ),
                    )
                    .with_hint("waypoints are numbered from 0 in file order"));
            }
            WaypointRef::Name(name) => name,
        };
        let hits: Vec<usize> = (0..n).filter(|&i| waypoints[i].name == *name).collect();
        match hits.as_slice() {
            [i] => Ok(*i),
            [] => {
                let all: Vec<String> = waypoints
                    .iter()
                    .enumerate()
                    .map(|(i, w)| format!("{i} '{}'", w.name))
                    .collect();
                Err(self
                    .error(key, format!("no waypoint named '{name}'"))
                    .with_hint(format!("the waypoints are: {}", all.join(", "))))
            }
            many => {
                let indices: Vec<String> = many.iter().map(|i| i.to_string()).collect();
                Err(self
                    .error(
                        key,
                        format!(
                            "'{name}' is ambiguous: it names waypoints {}",
                            indices.join(", ")
                        ),
                    )
                    .with_hint("use the waypoint's 0-based index instead"))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Resolver, edited_reference, fixture};

    /// Nodes per segment of the reference problem (6 waypoints) with `[grid]` replaced.
    fn grid(table: &str) -> Result<usize, String> {
        let text = edited_reference(0, "nodes_per_segment = 2", table);
        let (parsed, model) = fixture(&text);
        let r = Resolver::new(&parsed, &model).expect("a chain");
        r.grid(5)
            .map_err(|e| e.key().unwrap_or_default().to_string())
    }

    #[test]
    fn the_grid_takes_nodes_per_segment_or_a_total_that_fits() {
        assert_eq!(grid("nodes_per_segment = 3"), Ok(3));
        assert_eq!(grid("nodes = 16"), Ok(3));
        assert_eq!(grid("nodes_per_segment = 3\nnodes = 16"), Ok(3));
        assert_eq!(grid("nodes = 2"), Err("grid.nodes".into()));
        assert_eq!(grid("nodes = 12"), Err("grid.nodes".into()));
        assert_eq!(
            grid("nodes_per_segment = 3\nnodes = 11"),
            Err("grid.nodes".into())
        );
        assert_eq!(
            grid("nodes_per_segment = 0"),
            Err("grid.nodes_per_segment".into())
        );
        assert_eq!(grid(""), Err("grid".into()));
    }

    #[test]
    fn a_mismatched_total_suggests_the_nearest_that_fit() {
        let text = edited_reference(0, "nodes_per_segment = 2", "nodes = 1");
        let (parsed, model) = fixture(&text);
        let e = Resolver::new(&parsed, &model)
            .expect("a chain")
            .grid(5)
            .expect_err("no fit");
        let hint = e.diagnostic().hint.as_deref().expect("a hint");
        assert!(hint.contains("nodes = 6 or 11"), "{hint}");
    }
}
