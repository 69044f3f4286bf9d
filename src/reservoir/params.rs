//! Hyperparameters as a key → value table, from a TOML table or from `--set key=value` on the
//! command line, and their conversion into a model's validated `XParams`.

use serde::de::DeserializeOwned;

use crate::error::{Error, Result};

/// A model's hyperparameters as given by the user: `units = 100`, `sr = 0.9`, …
pub type ParamMap = toml::Table;

/// Parse `key=value` pairs (values in TOML syntax: `0.9`, `100`, `true`, `"text"`, `[1, 2]`; a
/// bare word is taken as a string) into a table. Errors name the offending pair.
pub fn parse_sets<S: AsRef<str>>(pairs: &[S]) -> Result<ParamMap> {
    let mut t = ParamMap::new();
    for p in pairs {
        let p = p.as_ref();
        let (k, v) = p.split_once('=').ok_or_else(|| {
            Error::param("--set", p, "key=value (e.g. --set sr=0.9)")
        })?;
        let k = k.trim();
        if k.is_empty() {
            return Err(Error::param("--set", p, "a non-empty key before `=`"));
        }
        let v = v.trim();
        let value = parse_value(v);
        t.insert(k.to_string(), value);
    }
    Ok(t)
}

fn parse_value(v: &str) -> toml::Value {
    let doc = format!("v = {v}");
    match doc.parse::<toml::Table>() {
        Ok(mut t) => t.remove("v").unwrap_or_else(|| toml::Value::String(v.to_string())),
        Err(_) => toml::Value::String(v.to_string()),
    }
}

/// Deserialize a model's params from the table. Unknown keys, wrong types and missing values
/// become `Error::Param` naming the model and the key.
pub fn from_map<T: DeserializeOwned>(model: &str, map: &ParamMap) -> Result<T> {
    T::deserialize(toml::Value::Table(map.clone())).map_err(|e| {
        let msg = e.to_string();
        let msg = msg.trim().replace('\n', " ");
        Error::Param {
            name: format!("{model} parameters"),
            value: toml::Value::Table(map.clone()).to_string().trim().replace('\n', ", "),
            expected: format!("valid keys and types for model `{model}` ({msg})"),
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Deserialize, Debug)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct P {
        #[serde(default)]
        sr: f64,
    }

    #[test]
    fn sets_parse_toml_values_and_unknown_key_is_named() {
        let t = parse_sets(&["sr=0.5", "name=abc", "n = 3"]).unwrap();
        assert_eq!(t["sr"].as_float(), Some(0.5));
        assert_eq!(t["name"].as_str(), Some("abc"));
        assert_eq!(t["n"].as_integer(), Some(3));
        let bad = parse_sets(&["srr=0.5"]).unwrap();
        let e = from_map::<P>("esn", &bad).unwrap_err().to_string();
        assert!(e.contains("srr") && e.contains("esn"), "{e}");
        assert!(parse_sets(&["novalue"]).is_err());
    }
}
