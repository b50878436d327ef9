//! One table per parameter struct: each field's name, label, kind, valid range and editing
//! hints, with accessors, written once and read by everything that needs them.
//!
//! [`crate::fur::FurParams::FIELDS`] and [`crate::fur_look::FurLook::FIELDS`] are such tables.
//! Validation walks the table ([`FieldSpec::check`]), the error text names the field and prints
//! the range from the table ([`FieldSpec::range_text`]), and the viewer builds its sliders,
//! drags, pickers and checkboxes from the same entries. Limits that involve several fields
//! (a product of sizes) are not per-field and stay as code in each struct's `validate`.
//!
//! This module is plain data and must not depend on any UI toolkit: the viewer maps
//! [`Hint`] to its own widgets.

use std::fmt;

/// Reads and writes one field of `T` (plain function pointers, so a table can be a `const`).
/// The variant is the field's kind.
pub enum Access<T> {
    /// A `u32` field.
    U32(fn(&T) -> &u32, fn(&mut T) -> &mut u32),
    /// A `u64` field.
    U64(fn(&T) -> &u64, fn(&mut T) -> &mut u64),
    /// An `f32` field.
    F32(fn(&T) -> &f32, fn(&mut T) -> &mut f32),
    /// An `[f32; 3]` field (a colour or a direction); the range applies to each component.
    Vec3(fn(&T) -> &[f32; 3], fn(&mut T) -> &mut [f32; 3]),
    /// A `bool` field.
    Bool(fn(&T) -> &bool, fn(&mut T) -> &mut bool),
}

// Derived `Clone`/`Copy` would demand `T: Copy`; fn pointers are always `Copy`.
impl<T> Clone for Access<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for Access<T> {}

/// Builds an [`Access`] and the field's name from the field itself, so the name in a table is
/// always the Rust (and serde) name: `field!(FurLook: F32 length)`.
macro_rules! field {
    ($ty:ty: $kind:ident $name:ident) => {
        (
            stringify!($name),
            $crate::field_table::Access::$kind(|t: &$ty| &t.$name, |t: &mut $ty| &mut t.$name),
        )
    };
}
pub(crate) use field;

/// What kind of value a field holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A `u32` or `u64`.
    Int,
    /// An `f32`.
    Float,
    /// An `[f32; 3]`.
    Vec3,
    /// A `bool`.
    Bool,
}

/// The values a field may take: inclusive on both ends. For [`Kind::Vec3`] it bounds each
/// component; a bool field has [`Range::Any`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Range {
    /// For [`Kind::Int`] fields.
    Int {
        /// Smallest valid value.
        min: u64,
        /// Largest valid value.
        max: u64,
    },
    /// For [`Kind::Float`] and [`Kind::Vec3`] fields.
    Float {
        /// Smallest valid value.
        min: f32,
        /// Largest valid value.
        max: f32,
    },
    /// Every value is valid (bool fields).
    Any,
}

/// A further rule on a field's value besides its range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    /// No further rule.
    None,
    /// The value must be a power of two (texture sizes).
    PowerOfTwo,
    /// 0 means "automatic" and is always valid; any other value must lie in the range. An
    /// editor turning automatic off starts from `manual`.
    ZeroIsAuto {
        /// The value an editor starts from when automatic is turned off.
        manual: f32,
    },
}

/// How an editor should present a numeric field.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hint {
    /// A slider with a linear track.
    Linear,
    /// A slider with a logarithmic track (ranges spanning decades).
    Log,
    /// A drag value (an unbounded-looking number: seeds, direction components).
    Drag,
    /// A colour picker (with drag values for components past 1 when the range allows them).
    Color,
}

/// How [`FieldSpec::range_text`] writes a range: each struct keeps its own message style.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Notation {
    /// "1 to 64", "a power of two from 4 to 4096", "three components, each 0 to 1".
    Words,
    /// "1..=64", "-100..=100 per component".
    Interval,
}

/// A field's value, copied out for checks and messages.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// An integer field's value.
    Int(u64),
    /// A float field's value.
    Float(f32),
    /// An `[f32; 3]` field's value.
    Vec3([f32; 3]),
    /// A bool field's value.
    Bool(bool),
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Int(v) => write!(f, "{v}"),
            Value::Float(v) => write!(f, "{v}"),
            Value::Vec3(v) => write!(f, "{v:?}"),
            Value::Bool(v) => write!(f, "{v}"),
        }
    }
}

/// One row of a field table.
pub struct FieldSpec<T> {
    /// The field's Rust and serde name (TOML key).
    pub name: &'static str,
    /// What an editor shows next to the widget (scripts find widgets by it).
    pub label: &'static str,
    /// The editor's section heading this field starts, if any.
    pub section: Option<&'static str>,
    /// Reads and writes the field; its variant is the field's [`Kind`].
    pub access: Access<T>,
    /// Every valid value.
    pub range: Range,
    /// A narrower default track for a slider (a common working range). The editor must still
    /// show and accept any value in [`FieldSpec::range`] outside it.
    pub track: Option<(f32, f32)>,
    /// How an editor presents the field.
    pub hint: Hint,
    /// Slider step or drag speed; 0 = the editor's default.
    pub step: f64,
    /// A further rule on valid values.
    pub rule: Rule,
}

impl<T> Clone for FieldSpec<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for FieldSpec<T> {}

impl<T> FieldSpec<T> {
    /// An integer field (`u32` or `u64`) valid from `min` to `max`.
    pub const fn int(
        (name, access): (&'static str, Access<T>),
        label: &'static str,
        min: u64,
        max: u64,
    ) -> Self {
        Self::new(name, access, label, Range::Int { min, max })
    }

    /// A float or `[f32; 3]` field valid from `min` to `max` (each component).
    pub const fn float(
        (name, access): (&'static str, Access<T>),
        label: &'static str,
        min: f32,
        max: f32,
    ) -> Self {
        Self::new(name, access, label, Range::Float { min, max })
    }

    /// A bool field.
    pub const fn flag((name, access): (&'static str, Access<T>), label: &'static str) -> Self {
        Self::new(name, access, label, Range::Any)
    }

    const fn new(name: &'static str, access: Access<T>, label: &'static str, range: Range) -> Self {
        FieldSpec {
            name,
            label,
            section: None,
            access,
            range,
            track: None,
            hint: Hint::Linear,
            step: 0.0,
            rule: Rule::None,
        }
    }

    /// Starts an editor section titled `title` at this field.
    pub const fn section(mut self, title: &'static str) -> Self {
        self.section = Some(title);
        self
    }

    /// A slider's default track, narrower than the valid range.
    pub const fn track(mut self, min: f32, max: f32) -> Self {
        self.track = Some((min, max));
        self
    }

    /// Presents the field with `hint` (default [`Hint::Linear`]).
    pub const fn hint(mut self, hint: Hint) -> Self {
        self.hint = hint;
        self
    }

    /// A logarithmic slider.
    pub const fn log(self) -> Self {
        self.hint(Hint::Log)
    }

    /// Slider step or drag speed; 0 = the editor's default.
    pub const fn step(mut self, step: f64) -> Self {
        self.step = step;
        self
    }

    /// Adds a further rule on valid values (default [`Rule::None`]).
    pub const fn rule(mut self, rule: Rule) -> Self {
        self.rule = rule;
        self
    }

    /// The kind of value the field holds, from its [`Access`].
    pub fn kind(&self) -> Kind {
        match self.access {
            Access::U32(..) | Access::U64(..) => Kind::Int,
            Access::F32(..) => Kind::Float,
            Access::Vec3(..) => Kind::Vec3,
            Access::Bool(..) => Kind::Bool,
        }
    }

    /// The field's value in `t`.
    pub fn get(&self, t: &T) -> Value {
        match self.access {
            Access::U32(get, _) => Value::Int(u64::from(*get(t))),
            Access::U64(get, _) => Value::Int(*get(t)),
            Access::F32(get, _) => Value::Float(*get(t)),
            Access::Vec3(get, _) => Value::Vec3(*get(t)),
            Access::Bool(get, _) => Value::Bool(*get(t)),
        }
    }

    /// Sets the field in `t` to `v`; false (and `t` unchanged) when `v` is of another kind or
    /// does not fit the field (a `u32` field given more than `u32::MAX`). No range check.
    pub fn set(&self, t: &mut T, v: Value) -> bool {
        match (self.access, v) {
            (Access::U32(_, m), Value::Int(v)) => match u32::try_from(v) {
                Ok(v) => *m(t) = v,
                Err(_) => return false,
            },
            (Access::U64(_, m), Value::Int(v)) => *m(t) = v,
            (Access::F32(_, m), Value::Float(v)) => *m(t) = v,
            (Access::Vec3(_, m), Value::Vec3(v)) => *m(t) = v,
            (Access::Bool(_, m), Value::Bool(v)) => *m(t) = v,
            _ => return false,
        }
        true
    }

    /// True when `v` is a valid value of this field: in range (NaN never is), and following
    /// the field's [`Rule`].
    pub fn accepts(&self, v: Value) -> bool {
        if let (Rule::ZeroIsAuto { .. }, Value::Float(x)) = (self.rule, v)
            && x == 0.0
        {
            return true;
        }
        let in_range = match (self.range, v) {
            (Range::Int { min, max }, Value::Int(x)) => (min..=max).contains(&x),
            (Range::Float { min, max }, Value::Float(x)) => (min..=max).contains(&x),
            (Range::Float { min, max }, Value::Vec3(c)) => {
                c.iter().all(|x| (min..=max).contains(x))
            }
            (Range::Any, Value::Bool(_)) => true,
            // A value of another kind than the range (a table mistake) is never valid.
            _ => false,
        };
        let rule = match (self.rule, v) {
            (Rule::PowerOfTwo, Value::Int(x)) => x.is_power_of_two(),
            _ => true,
        };
        in_range && rule
    }

    /// `Err(value)` with the field's value in `t` when it is not valid.
    pub fn check(&self, t: &T) -> Result<(), Value> {
        let v = self.get(t);
        if self.accepts(v) { Ok(()) } else { Err(v) }
    }

    /// The valid values in words, for error messages.
    pub fn range_text(&self, notation: Notation) -> String {
        let (lo, hi) = match self.range {
            Range::Int { min, max } => (min.to_string(), max.to_string()),
            Range::Float { min, max } => (min.to_string(), max.to_string()),
            Range::Any => return "true or false".into(),
        };
        let span = match notation {
            Notation::Words => format!("{lo} to {hi}"),
            Notation::Interval => format!("{lo}..={hi}"),
        };
        match (self.rule, self.kind(), notation) {
            (Rule::PowerOfTwo, _, _) => format!("a power of two from {lo} to {hi}"),
            (Rule::ZeroIsAuto { .. }, _, Notation::Words) => format!("0 (automatic) or {span}"),
            (Rule::ZeroIsAuto { .. }, _, Notation::Interval) => format!("0 (auto) or {span}"),
            (_, Kind::Vec3, Notation::Words) => format!("three components, each {span}"),
            (_, Kind::Vec3, Notation::Interval) => format!("{span} per component"),
            _ => span,
        }
    }

    /// The whole range as floats (for a slider); `None` for a bool.
    pub fn bounds(&self) -> Option<(f64, f64)> {
        match self.range {
            Range::Int { min, max } => Some((min as f64, max as f64)),
            Range::Float { min, max } => Some((f64::from(min), f64::from(max))),
            Range::Any => None,
        }
    }
}

/// The entry named `name` in `table`.
pub fn find<'a, T>(table: &'a [FieldSpec<T>], name: &str) -> Option<&'a FieldSpec<T>> {
    table.iter().find(|s| s.name == name)
}

/// The first field of `table` whose value in `t` is out of its range: its name, the value as
/// text and the range in `notation` (what a struct's `validate` reports).
pub fn first_out_of_range<T>(
    table: &[FieldSpec<T>],
    t: &T,
    notation: Notation,
) -> Option<(&'static str, String, String)> {
    table.iter().find_map(|spec| {
        let v = spec.check(t).err()?;
        Some((spec.name, v.to_string(), spec.range_text(notation)))
    })
}

/// Checks a table against its struct's default and serialised form; for each struct's tests.
/// `keys` are the struct's serialised field names (for example a TOML table's keys). Returns
/// every problem found, empty when the table is sound: each key in the table exactly once and
/// nothing else, the range's kind matching the field's, the track inside the range, and the
/// default value valid.
pub fn audit<T>(table: &[FieldSpec<T>], keys: &[String], default: &T) -> Vec<String> {
    let mut problems = Vec::new();
    for key in keys {
        let n = table.iter().filter(|s| s.name == key).count();
        if n != 1 {
            problems.push(format!("field `{key}` is in the table {n} times"));
        }
    }
    for s in table {
        if !keys.iter().any(|k| k == s.name) {
            problems.push(format!("`{}` in the table is not a field", s.name));
        }
        let kind_fits = matches!(
            (s.kind(), s.range),
            (Kind::Int, Range::Int { .. })
                | (Kind::Float | Kind::Vec3, Range::Float { .. })
                | (Kind::Bool, Range::Any)
        );
        if !kind_fits {
            problems.push(format!(
                "`{}`: range {:?} for a {:?}",
                s.name,
                s.range,
                s.kind()
            ));
        }
        if let (Some((lo, hi)), Some((min, max))) = (s.track, s.bounds())
            && !(min <= f64::from(lo) && lo < hi && f64::from(hi) <= max)
        {
            problems.push(format!("`{}`: track {lo}..{hi} outside its range", s.name));
        }
        if let Err(v) = s.check(default) {
            problems.push(format!(
                "`{}`: default {v} is not in {}",
                s.name,
                s.range_text(Notation::Words)
            ));
        }
    }
    problems
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Default)]
    struct S {
        n: u32,
        x: f32,
        c: [f32; 3],
        on: bool,
    }

    const TABLE: &[FieldSpec<S>] = &[
        FieldSpec::int(field!(S: U32 n), "n", 4, 64).rule(Rule::PowerOfTwo),
        FieldSpec::float(field!(S: F32 x), "x", 0.5, 1.0).rule(Rule::ZeroIsAuto { manual: 0.5 }),
        FieldSpec::float(field!(S: Vec3 c), "c", 0.0, 1.0),
        FieldSpec::flag(field!(S: Bool on), "on"),
    ];

    #[test]
    fn values_are_checked_against_range_and_rule() {
        let n = &TABLE[0];
        assert!(n.accepts(Value::Int(16)));
        assert!(!n.accepts(Value::Int(24)), "not a power of two");
        assert!(!n.accepts(Value::Int(128)), "past the range");
        let x = &TABLE[1];
        assert!(x.accepts(Value::Float(0.0)) && x.accepts(Value::Float(0.75)));
        assert!(!x.accepts(Value::Float(0.25)) && !x.accepts(Value::Float(f32::NAN)));
        assert!(!x.accepts(Value::Int(1)), "a value of another kind");
        let c = &TABLE[2];
        assert!(!c.accepts(Value::Vec3([0.5, 2.0, 0.0])));
        assert_eq!(
            c.range_text(Notation::Words),
            "three components, each 0 to 1"
        );
        assert_eq!(c.range_text(Notation::Interval), "0..=1 per component");
        assert_eq!(n.range_text(Notation::Words), "a power of two from 4 to 64");
    }

    #[test]
    fn accessors_read_and_write_the_named_field() {
        let mut s = S::default();
        assert!(TABLE[0].set(&mut s, Value::Int(8)));
        assert!(!TABLE[0].set(&mut s, Value::Int(u64::from(u32::MAX) + 1)));
        assert!(!TABLE[3].set(&mut s, Value::Float(1.0)), "kind mismatch");
        assert!(TABLE[3].set(&mut s, Value::Bool(true)));
        assert_eq!((s.n, s.on), (8, true));
        assert_eq!(TABLE[0].get(&s), Value::Int(8));
    }

    #[test]
    fn audit_finds_missing_doubled_and_invalid_entries() {
        let keys = |k: &[&str]| k.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        // S's default n = 0 is neither in 4..=64 nor a power of two.
        let problems = audit(TABLE, &keys(&["n", "x", "c", "on", "extra"]), &S::default());
        assert!(
            problems.iter().any(|p| p.contains("`extra`")),
            "{problems:?}"
        );
        assert!(
            problems.iter().any(|p| p.contains("`n`: default 0")),
            "{problems:?}"
        );
        assert_eq!(problems.len(), 2, "{problems:?}");
        let doubled = [TABLE[1], TABLE[1]];
        let s = S {
            x: 0.75,
            ..S::default()
        };
        let problems = audit(&doubled, &keys(&["x", "on"]), &s);
        assert_eq!(
            problems,
            [
                "field `x` is in the table 2 times",
                "field `on` is in the table 0 times"
            ]
        );
    }
}
