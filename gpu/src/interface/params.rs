//! The parameter block of a pass: its members, read from the shader's TOML, set by `--set`,
//! packed for the GPU and declared in WGSL.

use super::*;

/// The type of one member of the user's parameter block.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamType {
    F32,
    U32,
    I32,
}

impl ParamType {
    /// The WGSL type's name.
    pub fn wgsl(self) -> &'static str {
        match self {
            ParamType::F32 => "f32",
            ParamType::U32 => "u32",
            ParamType::I32 => "i32",
        }
    }
}

/// One member of the parameter block, with its value.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub name: String,
    pub ty: ParamType,
    pub value: f64,
}

/// The user's parameter block: scalars, in the order they are declared (alphabetical, as the
/// TOML table holds them), each 4 bytes; and the sample patterns the shader reads, each bound
/// as `var<uniform> <name>: array<vec4<f32>, capacity>` (the TOML's `[patterns]`;
/// [`pattern_capacity`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ParamBlock {
    pub params: Vec<Param>,
    /// (binding name, pattern): see [`PATTERNS`].
    pub patterns: Vec<(String, String)>,
    /// Where the block came from, for error messages: the TOML file read, or the one looked
    /// for and not found (empty for a built-in pass's block).
    pub origin: String,
}

impl ParamBlock {
    /// Read `[params] name = { type = "f32" | "u32" | "i32", default = … }` from TOML text;
    /// errors name the line and the member.
    pub fn from_toml(text: &str) -> std::result::Result<ParamBlock, String> {
        Self::parse_toml(text).map_err(|(key, e)| match key.and_then(|k| line_of(text, &k)) {
            Some(line) => format!("line {line}: {e}"),
            None => e,
        })
    }

    /// [`ParamBlock::from_toml`]'s work: an error with the dotted key it is about.
    fn parse_toml(text: &str) -> std::result::Result<ParamBlock, (Option<String>, String)> {
        let table: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| (None, e.to_string().trim_end().to_string()))?;
        let mut params = Vec::new();
        for key in table.keys() {
            if key != "params" && key != "patterns" {
                return Err((
                    Some(key.clone()),
                    format!("unknown table `{key}` (the file holds `[params]` and `[patterns]`)"),
                ));
            }
        }
        let mut patterns = Vec::new();
        if let Some(p) = table.get("patterns") {
            let toml::Value::Table(p) = p else {
                return Err((
                    Some("patterns".into()),
                    "`patterns` must be a table: name = \"pattern\"".into(),
                ));
            };
            for (name, pattern) in p {
                let what = |m: &str| {
                    (
                        Some(format!("patterns.{name}")),
                        format!("patterns.{name}: {m}"),
                    )
                };
                if !is_identifier(name) || BINDINGS.contains(&name.as_str()) {
                    return Err(what("not a usable WGSL name"));
                }
                let Some(pattern) = pattern.as_str() else {
                    return Err(what("expected the name of a pattern"));
                };
                if !PATTERNS.iter().any(|(n, _)| *n == pattern) {
                    let known: Vec<&str> = PATTERNS.iter().map(|(n, _)| *n).collect();
                    return Err(what(&format!(
                        "unknown pattern `{pattern}` (known: {})",
                        known.join(", ")
                    )));
                }
                patterns.push((name.clone(), pattern.to_string()));
            }
        }
        let Some(entries) = table.get("params") else {
            return Ok(ParamBlock {
                params: vec![],
                patterns,
                origin: String::new(),
            });
        };
        let toml::Value::Table(entries) = entries else {
            return Err((Some("params".into()), "`params` must be a table".into()));
        };
        for (name, decl) in entries {
            let what = |m: &str| {
                (
                    Some(format!("params.{name}")),
                    format!("params.{name}: {m}"),
                )
            };
            if !is_identifier(name) || BINDINGS.contains(&name.as_str()) {
                return Err(what("not a usable WGSL member name"));
            }
            let toml::Value::Table(decl) = decl else {
                return Err(what("expected { type = \"f32\", default = 0.5 }"));
            };
            let ty = match decl.get("type").and_then(|t| t.as_str()) {
                Some("f32") => ParamType::F32,
                Some("u32") => ParamType::U32,
                Some("i32") => ParamType::I32,
                Some(other) => {
                    return Err(what(&format!(
                        "type must be \"f32\", \"u32\" or \"i32\", got \"{other}\""
                    )));
                }
                None => {
                    return Err(what(
                        "needs a type: \"f32\", \"u32\" or \"i32\" (a text value)",
                    ));
                }
            };
            let value = match decl.get("default") {
                Some(toml::Value::Float(v)) => *v,
                Some(toml::Value::Integer(v)) => *v as f64,
                _ => return Err(what("needs a numeric default")),
            };
            for k in decl.keys() {
                if k != "type" && k != "default" {
                    return Err(what(&format!("unknown key `{k}` (known: type, default)")));
                }
            }
            let mut p = Param {
                name: name.clone(),
                ty,
                value: 0.0,
            };
            p.set(value).map_err(|e| what(&e))?;
            params.push(p);
        }
        Ok(ParamBlock {
            params,
            patterns,
            origin: String::new(),
        })
    }

    /// A built-in pass's block: its TOML `file`'s members, each given its value by `value`
    /// (from the pass's settings; every member must have one).
    pub fn builtin(toml: &str, file: &str, value: impl Fn(&str) -> Option<f64>) -> ParamBlock {
        let mut block =
            ParamBlock::from_toml(toml).unwrap_or_else(|e| panic!("{file} parses (tested): {e}"));
        for p in &mut block.params {
            p.value = value(&p.name)
                .unwrap_or_else(|| unreachable!("{file}'s member {} has no setting", p.name));
        }
        block
    }

    /// The RSM settings of this block: its `resolution` (the side of the maps a shader
    /// reading the `rsm` inputs is given), `samples`, `radius` and `occlusion_steps`,
    /// `RsmSettings`' defaults where it lacks one.
    pub fn rsm(&self) -> RsmSettings {
        let d = RsmSettings::default();
        RsmSettings {
            resolution: self.value("resolution").map_or(d.resolution, |v| v as u32),
            samples: self.value("samples").map_or(d.samples, |v| v as u32),
            radius: self.value("radius").map_or(d.radius, |v| v as f32),
            occlusion_steps: self
                .value("occlusion_steps")
                .map_or(d.occlusion_steps, |v| v as u32),
        }
    }

    /// The value of member `name`, if the block has it.
    pub fn value(&self, name: &str) -> Option<f64> {
        self.params.iter().find(|p| p.name == name).map(|p| p.value)
    }
}

impl ParamBlock {
    /// Set `name = text` (from `--set`), checked against the member's type.
    pub fn set(&mut self, name: &str, text: &str) -> std::result::Result<(), String> {
        let known = self
            .params
            .iter()
            .map(|p| p.name.as_str())
            .collect::<Vec<_>>()
            .join(", ");
        let p = self
            .params
            .iter_mut()
            .find(|p| p.name == name)
            .ok_or_else(|| {
                format!("params.{name}: not in the shader's parameter block (it has: {known})")
            })?;
        let v: f64 = text
            .trim()
            .parse()
            .map_err(|_| format!("params.{name}: cannot parse `{text}` as a number"))?;
        p.set(v).map_err(|e| format!("params.{name}: {e}"))
    }

    /// The WGSL struct `Params` (a placeholder member when the block is empty).
    pub fn wgsl(&self) -> String {
        let mut s = String::from("struct Params {\n");
        for p in &self.params {
            s += &format!("    {}: {},\n", p.name, p.ty.wgsl());
        }
        if self.params.is_empty() {
            s += "    unused: u32,\n";
        }
        s += "}\n";
        for (k, (name, pattern)) in self.patterns.iter().enumerate() {
            s += &format!(
                "// The `{pattern}` pattern.\n@group(0) @binding({}) var<uniform> {name}: array<vec4<f32>, {}>;\n",
                PATTERN_BINDING + k as u32,
                pattern_capacity(pattern)
            );
        }
        s
    }

    /// The block's bytes, padded to 16.
    pub fn bytes(&self) -> Vec<u8> {
        let mut out: Vec<u8> = Vec::new();
        for p in &self.params {
            let word = match p.ty {
                ParamType::F32 => (p.value as f32).to_bits(),
                ParamType::U32 => p.value as u32,
                ParamType::I32 => (p.value as i32) as u32,
            };
            out.extend(word.to_le_bytes());
        }
        out.resize(out.len().div_ceil(16).max(1) * 16, 0);
        out
    }
}

impl Param {
    fn set(&mut self, v: f64) -> std::result::Result<(), String> {
        let ok = match self.ty {
            ParamType::F32 => v.is_finite(),
            ParamType::U32 => v.fract() == 0.0 && (0.0..=u32::MAX as f64).contains(&v),
            ParamType::I32 => v.fract() == 0.0 && (i32::MIN as f64..=i32::MAX as f64).contains(&v),
        };
        if !ok {
            return Err(format!("{v} is not a valid {:?}", self.ty));
        }
        self.value = v;
        Ok(())
    }
}

/// naga's Debug names of scalar and vector types in a message, as WGSL writes them:
/// `Scalar(Scalar { kind: Float, width: 4 })` → `f32`, `Vector { size: Tri, scalar: Scalar {
/// kind: Uint, width: 4 } }` → `vec3<u32>`.
pub(super) fn wgsl_type_names(message: &str) -> String {
    let scalars = [
        ("Scalar { kind: Float, width: 4 }", "f32"),
        ("Scalar { kind: Uint, width: 4 }", "u32"),
        ("Scalar { kind: Sint, width: 4 }", "i32"),
        ("Scalar { kind: Bool, width: 1 }", "bool"),
        ("Scalar { kind: AbstractFloat, width: 8 }", "abstract float"),
        ("Scalar { kind: AbstractInt, width: 8 }", "abstract int"),
    ];
    let mut out = message.to_string();
    for (size, n) in [("Bi", 2), ("Tri", 3), ("Quad", 4)] {
        for (debug, name) in scalars {
            out = out.replace(
                &format!("Vector {{ size: {size}, scalar: {debug} }}"),
                &format!("vec{n}<{name}>"),
            );
        }
    }
    for (debug, name) in scalars {
        out = out.replace(&format!("Scalar({debug})"), name);
        out = out.replace(debug, name);
    }
    out
}

/// The line (1-based) of TOML `text` that declares the dotted `key` (`params.radius`,
/// `patterns.kernel`, `params`): its `name = …` line inside the `[first]` table, or its own
/// `[first.name]` header, or the table's header for a one-part key.
pub(super) fn line_of(text: &str, key: &str) -> Option<usize> {
    let (table, name) = match key.split_once('.') {
        Some((t, n)) => (t, Some(n)),
        None => (key, None),
    };
    let mut current = String::new();
    for (k, line) in text.lines().enumerate() {
        let code = line.split('#').next().unwrap_or("").trim();
        if let Some(header) = code.strip_prefix('[').and_then(|h| h.strip_suffix(']')) {
            current = header.trim().to_string();
            let whole = name.map_or(table.to_string(), |n| format!("{table}.{n}"));
            if current == whole {
                return Some(k + 1);
            }
            continue;
        }
        if let Some(n) = name
            && current == table
            && code
                .split_once('=')
                .is_some_and(|(lhs, _)| lhs.trim().trim_matches('"') == n)
        {
            return Some(k + 1);
        }
    }
    None
}

pub(super) fn is_identifier(s: &str) -> bool {
    let mut c = s.chars();
    c.next()
        .is_some_and(|f| f.is_ascii_alphabetic() || f == '_')
        && c.all(|ch| ch.is_ascii_alphanumeric() || ch == '_')
}
