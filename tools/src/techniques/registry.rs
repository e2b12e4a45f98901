//! Every technique, in the order the report, the bench and `ssgi techniques` list them.

use ssgi_reference::scene::settings::TableSchema;
use ssgi_reference::settings::{Key, Settings};
use ssgi_reference::temporal::accumulate::TemporalSettings;

use super::Entry;
use super::ao::{GTAO, HBAO, SSAO, SSAO_HEMISPHERE, SSILVB, VBAO};
use super::lights::DIRECT_LIGHTS;
use super::rsm::{RSM_EXHAUSTIVE, RSM_GATHER, RSM_INTERPOLATED, RSM_MULTIRES, RSM_SHOOT};
use super::ssdo::{SSDO, SSDO_INDIRECT, SSDO_MARCHED, SSDO_TWO_LAYER};

/// The registry: one entry per technique.
pub static REGISTRY: &[&dyn Entry] = &[
    &SSAO,
    &SSAO_HEMISPHERE,
    &HBAO,
    &GTAO,
    &VBAO,
    &super::unsharp::UNSHARP_AO,
    &super::spheres::SPHERE_AO,
    &super::starcraft::STARCRAFT_AO,
    &SSILVB,
    &SSDO,
    &SSDO_MARCHED,
    &SSDO_TWO_LAYER,
    &SSDO_INDIRECT,
    &DIRECT_LIGHTS,
    &RSM_GATHER,
    &RSM_INTERPOLATED,
    &RSM_SHOOT,
    &RSM_MULTIRES,
    &RSM_EXHAUSTIVE,
];

/// The technique tables a scene file may hold and the keys of each, as the registry gives them:
/// every table a technique reads, with the keys of every technique that reads it (each name
/// once). Scenes and settings files are checked against it when they load
/// (`ssgi_reference::scene::Scene::load_checked`); the scene layer itself knows no technique.
pub struct Schema;

/// The registry's schema.
pub static SCHEMA: Schema = Schema;

impl TableSchema for Schema {
    fn tables(&self) -> Vec<&'static str> {
        // The temporal stage's table, which any technique can put after itself.
        let mut tables: Vec<&'static str> = vec![TemporalSettings::TABLE];
        for t in REGISTRY {
            if !tables.contains(&t.table()) {
                tables.push(t.table());
            }
        }
        tables
    }

    fn keys(&self, table: &str) -> Option<Vec<&'static Key>> {
        if table == TemporalSettings::TABLE {
            return Some(
                TemporalSettings::KEYS
                    .iter()
                    .flat_map(|k| k.iter())
                    .collect(),
            );
        }
        let mut keys: Vec<&'static Key> = Vec::new();
        for t in REGISTRY.iter().filter(|t| t.table() == table) {
            for k in t.keys() {
                if !keys.iter().any(|o| o.name == k.key.name) {
                    keys.push(k.key);
                }
            }
        }
        (!keys.is_empty()).then_some(keys)
    }
}

/// The technique named `name`.
pub fn lookup(name: &str) -> Option<&'static dyn Entry> {
    REGISTRY.iter().copied().find(|t| t.name() == name)
}

/// Every technique's name, in the registry's order.
pub fn names() -> impl Iterator<Item = &'static str> {
    REGISTRY.iter().map(|t| t.name())
}

/// The techniques the report and the bench run.
pub fn reported() -> impl Iterator<Item = &'static dyn Entry> {
    REGISTRY.iter().copied().filter(|t| t.in_report())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_each_table_is_a_scene_table() {
        let mut seen = std::collections::HashSet::new();
        for t in REGISTRY {
            assert!(seen.insert(t.name()), "{} twice", t.name());
            // Its settings' schema agrees with their structs (fields, defaults, round trips).
            let errors = t.schema_errors();
            assert!(errors.is_empty(), "{}: {errors:?}", t.name());
            let keys = t.keys();
            let key = |name: &str| {
                keys.iter()
                    .find(|k| k.key.name == name && k.fixed.is_none())
            };
            // A shared radius is one of its keys, in metres; a fixed one is a length.
            match t.truth_at() {
                super::super::TruthAt::SharedRadius(name) => {
                    let k = key(name).unwrap_or_else(|| panic!("{}: no key `{name}`", t.name()));
                    assert_eq!(k.key.unit, "m", "{}: {name}", t.name());
                }
                super::super::TruthAt::FixedRadius(r) => assert!(r > 0.0, "{}", t.name()),
                super::super::TruthAt::NoRadius => {}
            }
            // The cost study's count is a count; the blur's switch is a flag.
            if let Some(name) = t.cost_count() {
                let k = key(name).unwrap_or_else(|| panic!("{}: no count `{name}`", t.name()));
                assert!(
                    matches!(k.key.range, ssgi_reference::settings::Range::Count { .. }),
                    "{}",
                    t.name()
                );
            }
            if let Some(name) = t.blur() {
                let k = key(name).unwrap_or_else(|| panic!("{}: no blur flag `{name}`", t.name()));
                assert!(
                    matches!(k.key.range, ssgi_reference::settings::Range::Flag),
                    "{}",
                    t.name()
                );
            }
            // An interface shader says what its probe records; a technique without one has none.
            assert_eq!(
                t.shader().is_some(),
                !t.probes().is_empty(),
                "{}: probes",
                t.name()
            );
            // A pinned key is one of the technique's own.
            for k in keys.iter().filter(|k| k.fixed.is_some()) {
                assert!(keys.iter().any(|o| o.key.name == k.key.name));
            }
            assert!(!t.doc().is_empty());
        }
    }

    /// Every key the scene loader accepts in a table is read by some technique of it (so a
    /// key cannot be valid in a scene file and yet reach nothing).
    #[test]
    fn every_table_key_is_read_by_a_technique() {
        for table in SCHEMA.tables() {
            // The accumulation stage's table is read by the stage, whatever the technique:
            // its keys are the stage's own.
            if table == TemporalSettings::TABLE {
                let stage: Vec<&str> = TemporalSettings::KEYS
                    .iter()
                    .flat_map(|k| k.iter().map(|k| k.name))
                    .collect();
                let listed: Vec<&str> =
                    SCHEMA.keys(table).unwrap().iter().map(|k| k.name).collect();
                assert_eq!(listed, stage);
                continue;
            }
            for key in SCHEMA.keys(table).unwrap() {
                let readers = REGISTRY.iter().filter(|t| {
                    t.table() == table
                        && t.keys()
                            .iter()
                            .any(|k| k.key.name == key.name && k.fixed.is_none())
                });
                assert!(
                    readers.count() > 0,
                    "[{table}] {} is read by nothing",
                    key.name
                );
            }
        }
    }

    /// The timing label follows the timer: every technique's GPU run, the RSM techniques'
    /// included, is timed by timestamps where the adapter has them.
    #[test]
    fn gpu_timing_labels_say_how_the_time_was_taken() {
        use ssgi_gpu::timing::TimingMethod::{GpuTimestamps, WallClock};
        let scene = crate::scenes::load(&crate::cli::SceneArgs {
            scene: "cornell-box".into(),
            width: Some(8),
            height: Some(8),
        })
        .unwrap();
        for t in REGISTRY {
            let c = t.configure(&scene, &[]).unwrap();
            assert_eq!(c.gpu_timing(false), WallClock, "{}", t.name());
            assert_eq!(c.gpu_timing(true), GpuTimestamps, "{}", t.name());
        }
    }
}
