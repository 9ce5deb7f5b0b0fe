//! `--set KEY=VALUE`: any scene key by its key path, as errors print it
//! (`light[0].focus=8`, `sphere[1].material.shininess=128`, `model=phong`,
//! `camera.eye=[0,-6,3]`), with a TOML value, applied to the file's table before it is
//! read. The scene is then validated exactly like the file, and an error at an overridden
//! key names the override as its source.

use crate::error::{Error, Result};

/// One override of a scene key.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// The key path as errors print it (`light[0].focus`).
    pub key: String,
    /// The value, a TOML value (a bare word that is not TOML is taken as a string:
    /// `model=phong`).
    pub value: toml::Value,
    /// Where it came from, for messages: `--set light[0].focus=8`.
    pub source: String,
    path: Vec<Segment>,
}

#[derive(Clone, Debug, PartialEq)]
enum Segment {
    Key(String),
    Index(String, usize),
}

impl Override {
    /// Parses `KEY=VALUE`; `flag` (`--set`, `--vary`) names it in messages.
    ///
    /// # Errors
    /// [`Error::Usage`] when there is no `=`, the key path is not `name`, `name[i]` joined
    /// by dots, or the value is empty.
    pub fn parse(arg: &str, flag: &str) -> Result<Override> {
        let usage =
            |why: &str| Error::Usage(format!("{flag} {arg}: {why}; write KEY=VALUE, e.g. light[0].focus=8"));
        let (key, value) = arg.split_once('=').ok_or_else(|| usage("no `=`"))?;
        let (key, value) = (key.trim(), value.trim());
        if value.is_empty() {
            return Err(usage("no value"));
        }
        let path =
            key.split('.').map(segment).collect::<Option<Vec<_>>>().ok_or_else(|| usage("not a key path"))?;
        // The key as errors print it (`light[00]` is `light[0]`), so `covers` matches them.
        let key = path
            .iter()
            .map(|s| match s {
                Segment::Key(k) => k.clone(),
                Segment::Index(k, i) => format!("{k}[{i}]"),
            })
            .collect::<Vec<_>>()
            .join(".");
        Ok(Override { key, value: toml_value(value), source: format!("{flag} {arg}"), path })
    }

    /// True when `key` (as an error names it) is this override's key or lies under it.
    #[must_use]
    pub fn covers(&self, key: &str) -> bool {
        key.strip_prefix(self.key.as_str())
            .is_some_and(|rest| rest.is_empty() || rest.starts_with(['.', '[']))
    }

    /// Sets the value in a scene file's table, creating the tables on the way.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the override when the path leads through an array element
    /// the scene does not have, or through a value that is not a table.
    ///
    /// # Panics
    /// Never: [`Override::parse`] makes a path of one segment at least.
    pub fn apply(&self, table: &mut toml::Table) -> Result<()> {
        let fail =
            |message: String| Error::Invalid { file: self.source.clone(), key: self.key.clone(), message };
        let mut at = table;
        let (last, init) = self.path.split_last().expect("a key path has a segment");
        for seg in init {
            at = match seg {
                Segment::Key(k) => {
                    match at.entry(k.clone()).or_insert_with(|| toml::Value::Table(toml::Table::new())) {
                        toml::Value::Table(t) => t,
                        _ => return Err(fail(format!("`{k}` is not a table"))),
                    }
                }
                Segment::Index(k, i) => element(at, k, *i).map_err(fail)?,
            };
        }
        match last {
            Segment::Key(k) => {
                at.insert(k.clone(), self.value.clone());
            }
            Segment::Index(k, i) => {
                let n = array_len(at, k);
                match at.get_mut(k).and_then(toml::Value::as_array_mut).and_then(|a| a.get_mut(*i)) {
                    Some(slot) => *slot = self.value.clone(),
                    None => return Err(fail(format!("does not exist: `{k}` has {n} elements"))),
                }
            }
        }
        Ok(())
    }
}

fn array_len(t: &toml::Table, k: &str) -> usize {
    t.get(k).and_then(toml::Value::as_array).map_or(0, Vec::len)
}

/// The table `k[i]` (an array of tables' element), or why there is none.
fn element<'t>(
    t: &'t mut toml::Table,
    k: &str,
    i: usize,
) -> std::result::Result<&'t mut toml::Table, String> {
    let n = array_len(t, k);
    match t.get_mut(k).and_then(toml::Value::as_array_mut).and_then(|a| a.get_mut(i)) {
        Some(toml::Value::Table(e)) => Ok(e),
        Some(_) => Err(format!("`{k}[{i}]` is not a table")),
        None => Err(format!("does not exist: the scene has {n} `{k}`")),
    }
}

/// `name` or `name[i]`.
fn segment(s: &str) -> Option<Segment> {
    let ok = |n: &str| !n.is_empty() && n.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    match s.split_once('[') {
        None => ok(s).then(|| Segment::Key(s.to_owned())),
        Some((name, rest)) => {
            let i = rest.strip_suffix(']')?.parse().ok()?;
            ok(name).then(|| Segment::Index(name.to_owned(), i))
        }
    }
}

/// A TOML value, or the text as a string when it is not one (`phong`).
fn toml_value(text: &str) -> toml::Value {
    format!("v = {text}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(text.to_owned()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> toml::Table {
        text.parse().unwrap()
    }

    #[test]
    fn values_are_toml_and_bare_words_strings() {
        let o = Override::parse("camera.eye=[0,-6,3]", "--set").unwrap();
        assert_eq!(o.value, toml::Value::Array(vec![0.into(), (-6).into(), 3.into()]));
        assert_eq!(
            Override::parse("model=phong", "--set").unwrap().value,
            toml::Value::String("phong".into())
        );
        assert_eq!(Override::parse("ambient = 0.5", "--set").unwrap().value, toml::Value::Float(0.5));
        for bad in ["model", "model=", "a..b=1", "light[x].focus=1", "=3"] {
            assert!(Override::parse(bad, "--set").is_err(), "{bad}");
        }
    }

    #[test]
    fn paths_create_tables_but_not_array_elements() {
        let mut t = table("[[light]]\ntype = \"point\"\n[[sphere]]\n");
        Override::parse("light[0].focus=8", "--set").unwrap().apply(&mut t).unwrap();
        Override::parse("sphere[0].material.shininess=128", "--set").unwrap().apply(&mut t).unwrap();
        Override::parse("camera.eye=[0,-6,3]", "--set").unwrap().apply(&mut t).unwrap();
        assert_eq!(t["light"][0]["focus"].as_integer(), Some(8));
        assert_eq!(t["sphere"][0]["material"]["shininess"].as_integer(), Some(128));
        assert_eq!(t["camera"]["eye"][1].as_integer(), Some(-6));
        let err =
            Override::parse("light[3].focus=8", "--set").unwrap().apply(&mut t).unwrap_err().to_string();
        assert!(err.starts_with("--set light[3].focus=8: light[3].focus: does not exist"), "{err}");
        assert!(err.contains("1 `light`"), "{err}");
    }

    #[test]
    fn an_override_covers_its_key_and_what_lies_under_it() {
        let o = Override::parse("sphere[1].material=1", "--set").unwrap();
        assert!(
            o.covers("sphere[1].material")
                && o.covers("sphere[1].material.ks")
                && o.covers("sphere[1].material[0]")
        );
        assert!(
            !o.covers("sphere[1].materials") && !o.covers("sphere[10].material") && !o.covers("sphere[1]")
        );
        let spelled = Override::parse("light[+00].focus=1", "--set").unwrap();
        assert_eq!(spelled.key, "light[0].focus");
        assert!(spelled.covers("light[0].focus"));
    }
}
