//! The technique tables a scene file may hold (`[ssao]`, `[rsm]`, …) and the check, made when
//! the scene is loaded, that every key in them is one that a technique of that table knows
//! with a value it can parse — so that a typo (`[ssoa]`, `radus = 0.3`) is an error naming its
//! line instead of a setting that is silently not applied. Ranges are checked when a technique
//! is configured (each technique's `validate`).

use crate::Error;
use crate::ao::gtao::GtaoSettings;
use crate::ao::hbao::HbaoSettings;
use crate::ao::ssao::SsaoSettings;
use crate::rsm::RsmSettings;
use crate::rsm::lowres::LowResSettings;
use crate::rsm::multires::MultiresSettings;
use crate::rsm::shoot::ShootSettings;
use crate::shadow::ShadowSettings;
use crate::ssdo::SsdoSettings;

/// The technique tables, in the order the README lists them.
pub const TABLES: [&str; 6] = ["ssao", "hbao", "gtao", "ssdo", "shadow", "rsm"];

/// Check one `key = value` of the table `table` (one of [`TABLES`]) by applying it to the
/// defaults of every settings type that reads that table. `[rsm]` is shared by the RSM
/// techniques: a key is valid when one of them knows it, and its value must parse for it.
pub fn check(table: &str, key: &str, value: &str) -> crate::Result<()> {
    match table {
        "ssao" => SsaoSettings::default().set(key, value),
        "hbao" => HbaoSettings::default().set(key, value),
        "gtao" => GtaoSettings::default().set(key, value),
        "ssdo" => SsdoSettings::default().set(key, value),
        "shadow" => ShadowSettings::default().set(key, value),
        "rsm" => {
            let results = [
                RsmSettings::default().set(key, value),
                LowResSettings::default().set(key, value),
                ShootSettings::default().set(key, value),
                MultiresSettings::default().set(key, value),
            ];
            let mut known = Vec::new();
            let mut first_error = None;
            for r in results {
                match r {
                    Ok(()) => return Ok(()),
                    Err(Error::UnknownSetting { known: k, .. }) => known.extend(k),
                    Err(e) => {
                        first_error.get_or_insert(e);
                    }
                }
            }
            match first_error {
                Some(e) => Err(e),
                None => {
                    let mut seen = std::collections::HashSet::new();
                    known.retain(|k| seen.insert(k.clone()));
                    Err(Error::UnknownSetting {
                        name: format!("rsm.{key}"),
                        known,
                    })
                }
            }
        }
        other => Err(Error::setting(
            other,
            format!("not a technique table (known: {})", TABLES.join(", ")),
        )),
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
