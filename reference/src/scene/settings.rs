//! The technique tables a scene file may hold (`[ssao]`, `[rsm]`, …) and the check, made when
//! the scene is loaded, that every key in them is one that a technique of that table knows
//! with a value it can parse — so that a typo (`[ssoa]`, `radus = 0.3`) is an error naming its
//! line instead of a setting that is silently not applied. Ranges are checked when a technique
//! is configured ([`crate::settings::Settings::validate`]).

use crate::Error;
use crate::ao::gtao::GtaoSettings;
use crate::ao::hbao::HbaoSettings;
use crate::ao::ssao::SsaoSettings;
use crate::ao::vbao::VbaoSettings;
use crate::rsm::RsmSettings;
use crate::rsm::lowres::LowResSettings;
use crate::rsm::multires::MultiresSettings;
use crate::rsm::shoot::ShootSettings;
use crate::settings::{Key, keys};
use crate::shadow::ShadowSettings;
use crate::ssdo::SsdoSettings;

/// The technique tables, in the order the README lists them.
pub const TABLES: [&str; 7] = ["ssao", "hbao", "gtao", "vbao", "ssdo", "shadow", "rsm"];

/// Every key of the table `table` (one of [`TABLES`]): the keys of every settings type that
/// reads it, each name once (`[rsm]` is shared by four: maps, low resolution, shooting and
/// splatting; `normal_threshold` belongs to two, with one range). `None` for another name.
pub fn table_keys(table: &str) -> Option<Vec<&'static Key>> {
    let mut all = match table {
        "ssao" => keys::<SsaoSettings>(),
        "hbao" => keys::<HbaoSettings>(),
        "gtao" => keys::<GtaoSettings>(),
        "vbao" => keys::<VbaoSettings>(),
        "ssdo" => keys::<SsdoSettings>(),
        "shadow" => keys::<ShadowSettings>(),
        "rsm" => [
            keys::<RsmSettings>(),
            keys::<LowResSettings>(),
            keys::<ShootSettings>(),
            keys::<MultiresSettings>(),
        ]
        .concat(),
        _ => return None,
    };
    let mut seen = std::collections::HashSet::new();
    all.retain(|k| seen.insert(k.name));
    Some(all)
}

/// Check one `key = value` of the table `table`: the key is one that a settings type of the
/// table knows and its text parses as that key's type. Ranges are checked when a technique is
/// configured (a rule between keys can only be checked once all are set).
pub fn check(table: &str, key: &str, value: &str) -> crate::Result<()> {
    let known = table_keys(table).ok_or_else(|| {
        Error::setting(
            table,
            format!("not a technique table (known: {})", TABLES.join(", ")),
        )
    })?;
    match known.iter().find(|k| k.name == key) {
        Some(k) => k.range.parse(&format!("{table}.{key}"), value).map(|_| ()),
        None => Err(crate::settings::unknown(table, key, known)),
    }
}

/// A table value as the techniques read it: a string's own text, anything else as TOML
/// writes it (`0.3`, `true`), the form `--set key=value` gives.
pub fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// What is wrong with a `--set` argument.
#[derive(Debug, PartialEq, Eq)]
pub enum SetError<'a> {
    /// No `=` in it.
    NoEquals,
    /// `other.key=value` where `other` is not the technique's table.
    OtherTable(&'a str),
}

/// Split `--set key=value` or `--set table.key=value` for a technique whose table is
/// `table` into (key, value), the key trimmed; the value is checked by the technique.
pub fn split_set<'a>(table: &str, set: &'a str) -> Result<(&'a str, &'a str), SetError<'a>> {
    let (key, value) = set.split_once('=').ok_or(SetError::NoEquals)?;
    let key = key.trim();
    match key.split_once('.') {
        Some((prefix, rest)) if prefix == table => Ok((rest, value)),
        Some((prefix, _)) => Err(SetError::OtherTable(prefix)),
        None => Ok((key, value)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_table_rejects_an_unknown_key_and_a_bad_value() {
        for table in TABLES {
            let e = check(table, "radus", "0.3").unwrap_err().to_string();
            assert!(e.contains("unknown setting (known:"), "{table}: {e}");
        }
        assert!(check("rsm", "factor", "4").is_ok());
        assert!(check("rsm", "bilinear", "false").is_ok());
        assert!(
            check("rsm", "stride", "x")
                .unwrap_err()
                .to_string()
                .contains("whole number")
        );
        let e = check("rsm", "stide", "8").unwrap_err().to_string();
        // The shared table lists every RSM technique's keys, once each.
        assert!(
            e.contains("stride") && e.contains("bilinear") && e.contains("factor"),
            "{e}"
        );
        assert_eq!(e.matches("normal_threshold").count(), 1, "{e}");
        assert!(check("ssao", "radius", "0.3").is_ok());
        assert!(check("ssao", "blur_depth", "0.1").is_ok());
    }

    #[test]
    fn set_arguments_split_into_key_and_value() {
        assert_eq!(split_set("ssao", "radius=0.3"), Ok(("radius", "0.3")));
        assert_eq!(
            split_set("ssao", " ssao.radius =0.3"),
            Ok(("radius", "0.3"))
        );
        assert_eq!(
            split_set("ssao", "hbao.radius=1"),
            Err(SetError::OtherTable("hbao"))
        );
        assert_eq!(split_set("ssao", "radius"), Err(SetError::NoEquals));
    }
}
