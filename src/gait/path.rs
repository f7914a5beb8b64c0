//! A gait-file field by its path (`states.early_s`, `gains.knee.kd`,
//! `states.curves.stance_knee_deg[1][1]`): read and written on the gait as a TOML value.

use crate::gait::Gait;

/// One step of a path: a table key or an array index.
#[derive(Debug, Clone, PartialEq)]
enum Step {
    Key(String),
    Index(usize),
}

/// The steps of `path`, or `None` if it is not `key(.key)*` with optional `[i]` after a key.
fn steps(path: &str) -> Option<Vec<Step>> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (key, rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        if key.is_empty() || !key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return None;
        }
        out.push(Step::Key(key.to_string()));
        let mut rest = rest;
        while let Some(tail) = rest.strip_prefix('[') {
            let close = tail.find(']')?;
            out.push(Step::Index(tail[..close].parse().ok()?));
            rest = &tail[close + 1..];
        }
        if !rest.is_empty() {
            return None;
        }
    }
    Some(out)
}

/// Whether `a` and `b` are the same field: the same steps once parsed (`x[01]` is `x[1]`);
/// a path that does not parse is the same as nothing.
pub fn same(a: &str, b: &str) -> bool {
    matches!((steps(a), steps(b)), (Some(x), Some(y)) if x == y)
}

/// The number at `path` in `value`, mutable; `None` if the path does not lead to a number.
fn number_mut<'a>(value: &'a mut toml::Value, steps: &[Step]) -> Option<&'a mut toml::Value> {
    let mut at = value;
    for step in steps {
        at = match step {
            Step::Key(k) => at.as_table_mut()?.get_mut(k)?,
            Step::Index(i) => at.as_array_mut()?.get_mut(*i)?,
        };
    }
    matches!(at, toml::Value::Float(_) | toml::Value::Integer(_)).then_some(at)
}

/// A gait as a TOML value, whose numbers are set by path.
#[derive(Debug, Clone)]
pub struct GaitValue(toml::Value);

impl GaitValue {
    /// The gait's fields as a TOML value.
    pub fn of(gait: &Gait) -> GaitValue {
        GaitValue(toml::Value::try_from(gait).expect("a gait serialises"))
    }

    /// The number at `path`; `None` if no number field has that path.
    pub fn get(&self, path: &str) -> Option<f64> {
        let mut copy = self.0.clone();
        match number_mut(&mut copy, &steps(path)?)? {
            toml::Value::Float(x) => Some(*x),
            toml::Value::Integer(i) => Some(*i as f64),
            _ => None,
        }
    }

    /// Sets the number at `path` (which [`GaitValue::get`] found) to `x`.
    pub fn set(&mut self, path: &str, x: f64) -> Option<()> {
        *number_mut(&mut self.0, &steps(path)?)? = toml::Value::Float(x);
        Some(())
    }

    /// The gait these fields make, unchecked (`Gait::validate` checks it); `Err` with the
    /// parser's message if a field no longer has its type.
    pub fn gait(&self) -> Result<Gait, String> {
        self.0.clone().try_into().map_err(|e| e.to_string())
    }
}
