//! The bundled cases as builders over a `toml::Table`, edited by dotted keys such as
//! `flight.airspeed` or `surface[0].nchord`. The edits are guarded: `set` and `remove` panic
//! when the key is not there (`set` also when the value's type changes), `insert` and
//! `add_table` when it is, and every edit when a table on the way is missing, so that a typo
//! or a changed bundled scenario fails the test instead of adding a stray key.

use std::path::{Path, PathBuf};

use toml::{Table, Value};

/// A scenario as a TOML table, and the name of its file.
#[derive(Clone, Debug)]
pub struct Scenario {
    name: String,
    table: Table,
}

impl Scenario {
    /// `scenarios/<name>.toml`.
    pub fn bundled(name: &str) -> Scenario {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios")
            .join(format!("{name}.toml"));
        let text = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
        Scenario {
            name: name.to_string(),
            table: parse_table(&text, name),
        }
    }

    /// The BACT-like section of `bact_section_gust` on the tests' coarse mesh (4 x 8 elements
    /// per half wing), with `[aero] k = [0.0]` and without the `doublet frf` / `doublet psd`
    /// tables (which name the flap's command and need the airspeed).
    pub fn bact_section() -> Scenario {
        Scenario::bundled("bact_section_gust")
            .set("surface[0].nchord", 4)
            .set("surface[0].nspan", 8)
            .set("aero.k", vec![0.0])
            .remove("frequency_response")
            .remove("turbulence")
    }

    /// [`Scenario::bact_section`] with its flap over span fractions [0.5, 0.75] (element
    /// boundaries of the coarse mesh's 8 spanwise elements).
    pub fn bact_section_with_flap() -> Scenario {
        Scenario::bact_section().set("control_surface[0].span", vec![0.5, 0.75])
    }

    /// A rigid rectangular wing of aspect ratio `ar` for the 2-D limits: chord 2b (b = 1),
    /// mirrored, M = 0, `nchord` chordwise and square elements (`nchord` ar / 2 spanwise per
    /// half), `[aero] k = [0.0]` and no modes (add them with `push("aero.mode", ..)`).
    pub fn long_rectangular_wing(ar: usize, nchord: usize) -> Scenario {
        let nspan = nchord * ar / 2;
        let text = format!(
            "[reference]\nsemichord = 1.0\n[flow]\nmach = 0.0\n[[surface]]\nname = \"wing\"\n\
             root_le = [0.0, 0.0]\nroot_chord = 2.0\ntip_le = [0.0, {ar}]\ntip_chord = 2.0\n\
             nchord = {nchord}\nnspan = {nspan}\nmirror = true\n[aero]\nk = [0.0]\n"
        );
        Scenario {
            name: format!("wing_ar{ar}"),
            table: parse_table(&text, "long_rectangular_wing"),
        }
    }

    /// The rigid rectangular wing of aspect ratio 2 of `rfa_ar2_rigid_wing`.
    pub fn ar2_wing() -> Scenario {
        Scenario::bundled("rfa_ar2_rigid_wing")
    }

    /// Written as `<name>.toml` (the `name` key, if any, is left as it is).
    pub fn named(mut self, name: &str) -> Scenario {
        self.name = name.to_string();
        self
    }

    /// The value of `key`; panics if it is not there.
    pub fn get(&self, key: &str) -> &Value {
        let mut steps = key.split('.');
        let mut value = lookup(&self.table, steps.next().unwrap_or(""), key);
        for step in steps {
            value = value
                .and_then(Value::as_table)
                .and_then(|t| lookup(t, step, key));
        }
        value.unwrap_or_else(|| panic!("`{key}` is not in the case"))
    }

    /// `key`'s value replaced by `value` of the same TOML type; panics if `key` is not there.
    pub fn set(mut self, key: &str, value: impl Into<Value>) -> Scenario {
        let value = value.into();
        let (table, last) = holder(&mut self.table, key);
        let slot = entry(table, last, key)
            .unwrap_or_else(|| panic!("`{key}` is not in the case (`insert` adds a key)"));
        assert_eq!(
            slot.type_str(),
            value.type_str(),
            "`{key}`: a {} set to a {}",
            slot.type_str(),
            value.type_str()
        );
        *slot = value;
        self
    }

    /// The new key `key` = `value`; panics if it is there or its table is not.
    pub fn insert(mut self, key: &str, value: impl Into<Value>) -> Scenario {
        let (table, last) = holder(&mut self.table, key);
        assert!(
            table
                .insert(plain(last, key).into(), value.into())
                .is_none(),
            "`{key}` is already in the case (`set` changes it)"
        );
        self
    }

    /// The new table `key` with the keys of the TOML text `body`.
    pub fn add_table(self, key: &str, body: &str) -> Scenario {
        let new = parse_table(body, key);
        self.insert(key, new)
    }

    /// A table with the keys of `body` appended to the array of tables `key` (`[[key]]`),
    /// which is created if there is none yet.
    pub fn push(mut self, key: &str, body: &str) -> Scenario {
        let new = parse_table(body, key);
        let (table, last) = holder(&mut self.table, key);
        table
            .entry(plain(last, key))
            .or_insert_with(|| Value::Array(Vec::new()))
            .as_array_mut()
            .unwrap_or_else(|| panic!("`{key}` is not an array of tables"))
            .push(Value::Table(new));
        self
    }

    /// Without `key` (a value or a whole table); panics if it is not there.
    pub fn remove(mut self, key: &str) -> Scenario {
        let (table, last) = holder(&mut self.table, key);
        assert!(
            table.remove(plain(last, key)).is_some(),
            "`{key}` is not in the case"
        );
        self
    }

    /// Only the `[[aero.mode]]` tables named `names`, in that order.
    pub fn modes(mut self, names: &[&str]) -> Scenario {
        let (table, _) = holder(&mut self.table, "aero.mode");
        let modes = table
            .get("mode")
            .and_then(Value::as_array)
            .expect("`aero.mode` is not in the case");
        let kept = names
            .iter()
            .map(|n| {
                modes
                    .iter()
                    .find(|m| m.get("name").and_then(Value::as_str) == Some(*n))
                    .unwrap_or_else(|| panic!("no aero mode `{n}` in the case"))
                    .clone()
            })
            .collect();
        table.insert("mode".into(), Value::Array(kept));
        self
    }

    /// The case as TOML text (keys in alphabetical order, without the bundled comments).
    pub fn text(&self) -> String {
        self.table.to_string()
    }

    /// `dir/<name>.toml`, written.
    pub fn write(&self, dir: &Path) -> PathBuf {
        let path = dir.join(format!("{}.toml", self.name));
        std::fs::write(&path, self.text())
            .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
        path
    }
}

/// The TOML text `text` (of `what`) as a table, panicking on a syntax error.
fn parse_table(text: &str, what: &str) -> Table {
    text.parse()
        .unwrap_or_else(|e| panic!("`{what}` is not valid TOML: {e}"))
}

/// The table that holds the last step of the dotted `key`, and that step; panics if a table
/// on the way is missing.
fn holder<'t, 'k>(mut table: &'t mut Table, key: &'k str) -> (&'t mut Table, &'k str) {
    let (path, last) = key.rsplit_once('.').unwrap_or(("", key));
    for step in path.split('.').filter(|s| !s.is_empty()) {
        table = match entry(table, step, key) {
            Some(Value::Table(t)) => t,
            _ => panic!("`{key}`: there is no table `{step}` in the case"),
        };
    }
    (table, last)
}

/// One step of a key, `name` or `name[index]` (an element of an array), split.
fn split_step<'s>(step: &'s str, key: &str) -> (&'s str, Option<usize>) {
    match step.split_once('[') {
        None => (step, None),
        Some((name, index)) => {
            let i = index
                .strip_suffix(']')
                .and_then(|i| i.parse().ok())
                .unwrap_or_else(|| panic!("`{key}`: bad index in `{step}`"));
            (name, Some(i))
        }
    }
}

/// The value of one step of `key` in `table`.
fn lookup<'t>(table: &'t Table, at: &str, key: &str) -> Option<&'t Value> {
    match split_step(at, key) {
        (name, None) => table.get(name),
        (name, Some(i)) => table.get(name)?.as_array()?.get(i),
    }
}

/// The value of one step of `key` in `table`, to change.
fn entry<'t>(table: &'t mut Table, at: &str, key: &str) -> Option<&'t mut Value> {
    match split_step(at, key) {
        (name, None) => table.get_mut(name),
        (name, Some(i)) => table.get_mut(name)?.as_array_mut()?.get_mut(i),
    }
}

/// `key`'s last step, which must name a key of a table (not an element of an array).
fn plain<'k>(last: &'k str, key: &str) -> &'k str {
    assert!(!last.contains('['), "`{key}`: name a key, not an element");
    last
}
