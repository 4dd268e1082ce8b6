//! The hand-written mirrors of the Rust types hold to them: the committed JSON Schema of the GoFa
//! program (`schema/gofa-program.schema.json`) and the TypeScript declarations of the package
//! (`src/wasm/planner.rs`) have, at every level, exactly the fields the Rust types serialize. The
//! Rust side is the JSON Schema schemars derives from the types, so a field added in Rust fails
//! here until both mirrors have it (and one dropped from Rust, until they drop it).

use std::collections::BTreeMap;

use serde_json::Value;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The structure two descriptions of a JSON value are compared on: objects by their keys,
/// arrays by their items, tagged unions by their tags; anything else (numbers, strings, tuples,
/// maps) is a leaf. An open object (a TypeScript index signature, a schema's
/// `additionalProperties` schema) takes keys beyond its own: the metrics, one per criterion,
/// so that a criterion added in `cost.rs` needs no edit of the mirrors.
#[derive(Clone, Debug)]
enum Shape {
    Object(BTreeMap<String, Shape>),
    Open(BTreeMap<String, Shape>),
    Array(Box<Shape>),
    Tagged(BTreeMap<String, Shape>),
    Leaf,
}

/// The shape of a JSON Schema `s` (its `$ref`s resolved against `root`).
fn of_schema(s: &Value, root: &Value) -> Shape {
    let s = resolve(s, root);
    for key in ["oneOf", "anyOf"] {
        if let Some(Value::Array(alts)) = s.get(key) {
            let alts: Vec<&Value> = alts
                .iter()
                .map(|a| resolve(a, root))
                .filter(|a| a.get("type") != Some(&"null".into()))
                .collect();
            let mut tagged = BTreeMap::new();
            for a in &alts {
                let Shape::Object(fields) = of_schema(a, root) else { break };
                for tag in tags(a.pointer("/properties/type")) {
                    tagged.insert(tag, Shape::Object(fields.clone()));
                }
            }
            if !tagged.is_empty() {
                return Shape::Tagged(tagged);
            }
            return if alts.len() == 1 { of_schema(alts[0], root) } else { Shape::Leaf };
        }
    }
    if let Some(Value::Object(props)) = s.get("properties") {
        let fields = props.iter().map(|(k, v)| (k.clone(), of_schema(v, root))).collect();
        return if s.get("additionalProperties").is_some_and(Value::is_object) {
            Shape::Open(fields)
        } else {
            Shape::Object(fields)
        };
    }
    if let Some(items @ Value::Object(_)) = s.get("items") {
        return Shape::Array(Box::new(of_schema(items, root)));
    }
    Shape::Leaf
}

fn resolve<'a>(s: &'a Value, root: &'a Value) -> &'a Value {
    match s.get("$ref").and_then(Value::as_str) {
        Some(r) => resolve(root.pointer(r.trim_start_matches('#')).unwrap_or_else(|| panic!("no {r}")), root),
        None => s,
    }
}

/// The tag values a variant's `type` property allows (`const` or `enum`).
fn tags(v: Option<&Value>) -> Vec<String> {
    let Some(v) = v else { return Vec::new() };
    if let Some(c) = v.get("const").and_then(Value::as_str) {
        return vec![c.to_owned()];
    }
    v.get("enum")
        .and_then(Value::as_array)
        .map_or(Vec::new(), |e| e.iter().filter_map(|x| x.as_str().map(str::to_owned)).collect())
}

/// A TypeScript type, parsed as far as the declarations use the language.
#[derive(Clone, Debug)]
enum Ts {
    /// Fields, and whether an index signature opens it.
    Object(Vec<(String, Ts)>, bool),
    Array(Box<Ts>),
    Union(Vec<Ts>),
    Named(String, Vec<Ts>),
    Index(Box<Ts>, String),
    Literal(String),
    Other,
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
}

impl Parser<'_> {
    fn skip(&mut self) {
        while self.i < self.s.len() && (self.s[self.i] as char).is_whitespace() {
            self.i += 1;
        }
    }
    fn peek(&mut self) -> u8 {
        self.skip();
        self.s.get(self.i).copied().unwrap_or(0)
    }
    fn eat(&mut self, c: u8) -> bool {
        if self.peek() == c {
            self.i += 1;
            true
        } else {
            false
        }
    }
    fn ident(&mut self) -> String {
        self.skip();
        let start = self.i;
        while self.i < self.s.len() && (self.s[self.i].is_ascii_alphanumeric() || self.s[self.i] == b'_') {
            self.i += 1;
        }
        String::from_utf8_lossy(&self.s[start..self.i]).into_owned()
    }
    fn quoted(&mut self) -> String {
        let q = self.s[self.i];
        self.i += 1;
        let start = self.i;
        while self.s[self.i] != q {
            self.i += 1;
        }
        self.i += 1;
        String::from_utf8_lossy(&self.s[start..self.i - 1]).into_owned()
    }
    fn union(&mut self) -> Ts {
        self.eat(b'|');
        let mut alts = vec![self.postfix()];
        while self.eat(b'|') {
            alts.push(self.postfix());
        }
        if alts.len() == 1 {
            alts.pop().unwrap()
        } else {
            Ts::Union(alts)
        }
    }
    fn postfix(&mut self) -> Ts {
        let mut t = self.primary();
        while self.peek() == b'[' {
            self.i += 1;
            if self.eat(b']') {
                t = Ts::Array(Box::new(t));
            } else {
                self.skip();
                let key = self.quoted();
                assert!(self.eat(b']'));
                t = Ts::Index(Box::new(t), key);
            }
        }
        t
    }
    fn primary(&mut self) -> Ts {
        match self.peek() {
            b'{' => {
                self.i += 1;
                let mut fields = Vec::new();
                let mut open = false;
                while !self.eat(b'}') {
                    if self.eat(b'[') {
                        // An index signature `[key: string]: T`.
                        while self.s[self.i] != b']' {
                            self.i += 1;
                        }
                        self.i += 1;
                        assert!(self.eat(b':'));
                        self.union();
                        self.eat(b';');
                        open = true;
                        continue;
                    }
                    let name = self.ident();
                    if self.eat(b'(') {
                        // A method: not data.
                        let mut depth = 1;
                        while depth > 0 {
                            match self.s[self.i] {
                                b'(' => depth += 1,
                                b')' => depth -= 1,
                                _ => {}
                            }
                            self.i += 1;
                        }
                        self.eat(b':');
                        self.union();
                    } else {
                        self.eat(b'?');
                        assert!(self.eat(b':'), "a field after {name}");
                        fields.push((name, self.union()));
                    }
                    self.eat(b';');
                    self.eat(b',');
                }
                Ts::Object(fields, open)
            }
            b'[' => {
                self.i += 1;
                while !self.eat(b']') {
                    self.union();
                    self.eat(b',');
                }
                Ts::Other
            }
            b'(' => {
                // A function type `(args) => T` (not data), or a parenthesised type.
                let open = self.i;
                let mut depth = 0;
                loop {
                    match self.s[self.i] {
                        b'(' => depth += 1,
                        b')' => depth -= 1,
                        _ => {}
                    }
                    self.i += 1;
                    if depth == 0 {
                        break;
                    }
                }
                self.skip();
                if self.s[self.i..].starts_with(b"=>") {
                    self.i += 2;
                    self.union();
                    return Ts::Other;
                }
                self.i = open + 1;
                let t = self.union();
                assert!(self.eat(b')'));
                t
            }
            b'"' | b'\'' | b'`' => Ts::Literal(self.quoted()),
            _ => {
                let name = self.ident();
                let mut args = Vec::new();
                if self.eat(b'<') {
                    loop {
                        args.push(self.union());
                        if !self.eat(b',') {
                            break;
                        }
                    }
                    assert!(self.eat(b'>'));
                }
                Ts::Named(name, args)
            }
        }
    }
}

/// The declarations' named types: interfaces and type aliases.
fn declarations() -> BTreeMap<String, Ts> {
    let text = std::fs::read_to_string(format!("{ROOT}/src/wasm/planner.rs")).unwrap();
    let start = text.find("const TYPES: &'static str = r#\"").unwrap();
    let body = &text[start..];
    let body = &body[body.find('"').unwrap() + 1..body.find("\"#;").unwrap()];
    // Comments out.
    let mut clean = String::new();
    let mut rest = body;
    while let Some(at) = rest.find("/*") {
        clean.push_str(&rest[..at]);
        rest = &rest[rest[at..].find("*/").map_or(rest.len(), |e| at + e + 2)..];
    }
    clean.push_str(rest);
    let clean: String = clean
        .lines()
        .map(|l| l.split(" //").next().unwrap_or(""))
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n");
    let mut out = BTreeMap::new();
    let mut p = Parser { s: clean.as_bytes(), i: 0 };
    loop {
        p.skip();
        if p.i >= p.s.len() {
            break;
        }
        assert_eq!(p.ident(), "export");
        match p.ident().as_str() {
            "interface" => {
                let name = p.ident();
                out.insert(name, p.primary());
            }
            "type" => {
                let name = p.ident();
                assert!(p.eat(b'='));
                out.insert(name, p.union());
                p.eat(b';');
            }
            other => panic!("export {other}"),
        }
    }
    out
}

/// The shape of a TypeScript type.
fn of_ts(t: &Ts, decls: &BTreeMap<String, Ts>) -> Shape {
    match t {
        Ts::Object(fields, open) => {
            let fields = fields.iter().map(|(k, v)| (k.clone(), of_ts(v, decls))).collect();
            if *open {
                Shape::Open(fields)
            } else {
                Shape::Object(fields)
            }
        }
        Ts::Array(item) => Shape::Array(Box::new(of_ts(item, decls))),
        Ts::Named(name, args) if name == "Partial" => of_ts(&args[0], decls),
        Ts::Named(name, _) => decls.get(name).map_or(Shape::Leaf, |d| of_ts(d, decls)),
        Ts::Index(base, key) => match of_ts(base, decls) {
            Shape::Object(fields) => fields.get(key).cloned().unwrap_or(Shape::Leaf),
            _ => Shape::Leaf,
        },
        Ts::Union(alts) => {
            let alts: Vec<&Ts> = alts
                .iter()
                .filter(|a| !matches!(a, Ts::Named(n, _) if n == "null" || n == "undefined"))
                .collect();
            let mut tagged = BTreeMap::new();
            for a in &alts {
                let Shape::Object(fields) = of_ts(a, decls) else { break };
                let Ts::Object(raw, _) = a else { break };
                let tag = raw.iter().find(|(k, _)| k == "type").map(|(_, v)| v.clone());
                let values = match tag {
                    Some(Ts::Literal(l)) => vec![l],
                    Some(Ts::Union(ls)) => ls
                        .iter()
                        .filter_map(|l| if let Ts::Literal(l) = l { Some(l.clone()) } else { None })
                        .collect(),
                    _ => Vec::new(),
                };
                for v in values {
                    tagged.insert(v, Shape::Object(fields.clone()));
                }
            }
            if !tagged.is_empty() {
                Shape::Tagged(tagged)
            } else if alts.len() == 1 {
                of_ts(alts[0], decls)
            } else {
                Shape::Leaf
            }
        }
        Ts::Literal(_) | Ts::Other => Shape::Leaf,
    }
}

/// Where `mirror` differs from `rust`: a field one has and the other lacks, at its path.
fn differences(rust: &Shape, mirror: &Shape, path: &str, out: &mut Vec<String>) {
    match (rust, mirror) {
        (Shape::Object(a) | Shape::Open(a), Shape::Object(b) | Shape::Open(b))
        | (Shape::Tagged(a), Shape::Tagged(b)) => {
            let open = matches!(mirror, Shape::Open(_));
            for k in a.keys().filter(|k| !b.contains_key(*k) && !open) {
                out.push(format!("{path}.{k}: in Rust, missing from the mirror"));
            }
            for k in b.keys().filter(|k| !a.contains_key(*k)) {
                out.push(format!("{path}.{k}: in the mirror, not in Rust"));
            }
            for (k, v) in a {
                if let Some(w) = b.get(k) {
                    differences(v, w, &format!("{path}.{k}"), out);
                }
            }
        }
        (Shape::Array(a), Shape::Array(b)) => differences(a, b, &format!("{path}[]"), out),
        (Shape::Leaf, _) | (_, Shape::Leaf) => {}
        (a, b) => out.push(format!("{path}: Rust has {a:?}, the mirror {b:?}")),
    }
}

fn rust_shape<T: schemars::JsonSchema>() -> Shape {
    let schema = serde_json::to_value(schemars::schema_for!(T)).unwrap();
    of_schema(&schema, &schema)
}

/// How many fields a shape has, at every level.
fn fields(s: &Shape) -> usize {
    match s {
        Shape::Object(f) | Shape::Open(f) | Shape::Tagged(f) => {
            f.len() + f.values().map(fields).sum::<usize>()
        }
        Shape::Array(item) => fields(item),
        Shape::Leaf => 0,
    }
}

/// Differences between the Rust types and their mirrors, by (Rust type, mirror).
fn all_differences() -> Vec<String> {
    let committed: Value = serde_json::from_str(
        &std::fs::read_to_string(format!("{ROOT}/schema/gofa-program.schema.json")).unwrap(),
    )
    .unwrap();
    let decls = declarations();
    let ts = |name: &str| of_ts(decls.get(name).unwrap_or_else(|| panic!("no declaration {name}")), &decls);
    let pairs = [
        ("Program ~ schema", rust_shape::<cartonfold::Program>(), of_schema(&committed, &committed)),
        ("Program ~ GofaProgram", rust_shape::<cartonfold::Program>(), ts("GofaProgram")),
        ("Plan ~ Plan", rust_shape::<cartonfold::Plan>(), ts("Plan")),
        ("CartonSpec ~ CartonSpec", rust_shape::<cartonfold::CartonSpec>(), ts("CartonSpec")),
        ("CellSpec ~ CellSpec", rust_shape::<cartonfold::CellSpec>(), ts("CellSpec")),
        ("Progress ~ Progress", rust_shape::<cartonfold::Progress>(), ts("Progress")),
        ("ImportOptions ~ ImportOptions", rust_shape::<cartonfold::ImportOptions>(), ts("ImportOptions")),
        ("Variant ~ RobotVariant", rust_shape::<cartonfold::Variant>(), ts("RobotVariant")),
        ("PresetInfo ~ PresetInfo", rust_shape::<cartonfold::PresetInfo>(), ts("PresetInfo")),
    ];
    let mut out = Vec::new();
    for (what, rust, mirror) in &pairs {
        assert!(matches!(rust, Shape::Object(f) if f.len() >= 2), "{what}: {rust:?}");
        println!("{what}: {} fields compared", fields(rust));
        differences(rust, mirror, what, &mut out);
    }
    out
}

#[test]
fn the_schema_and_the_typescript_have_every_field_of_the_rust_types() {
    let out = all_differences();
    assert!(out.is_empty(), "the mirrors differ from the Rust types:\n{}", out.join("\n"));
}

#[test]
fn a_field_missing_from_a_mirror_is_found() {
    // The comparison itself: a Rust field a mirror lacks, and a mirror's field Rust lacks.
    let rust = Shape::Object(
        [
            ("a".into(), Shape::Leaf),
            ("b".into(), Shape::Array(Box::new(Shape::Object([("c".into(), Shape::Leaf)].into())))),
        ]
        .into(),
    );
    let mirror = Shape::Object(
        [
            ("a".into(), Shape::Leaf),
            ("b".into(), Shape::Array(Box::new(Shape::Object([("d".into(), Shape::Leaf)].into())))),
        ]
        .into(),
    );
    let mut out = Vec::new();
    differences(&rust, &mirror, "T", &mut out);
    assert_eq!(out, ["T.b[].c: in Rust, missing from the mirror", "T.b[].d: in the mirror, not in Rust"]);
}
