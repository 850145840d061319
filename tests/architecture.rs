//! The rules of ARCHITECTURE.md that a machine can check, over the source text of every
//! crate of the workspace:
//!
//! - no import circle between the files of a crate: file A names something of file B
//!   (`use crate::b::X`, `super::b::f(...)`, `crate::b::X` in code) and B, directly or
//!   through others, names something of A. A module's `mod` declarations are not uses;
//!   method calls are not seen (they name no path), which is why the rule is about names;
//!   a `pub use` re-export is a module's facade: a name used through it is a use of the
//!   file that defines it, and the re-export itself is no use;
//! - no source file over 600 lines, tests excepted (`tests/`, `benches/`, and a file's
//!   `#[cfg(test)] mod tests` at its end);
//! - the layers: shading-core names neither wgpu nor egui nor eframe, and shading-gpu
//!   names neither the app (`shadelab`) nor egui nor eframe; in the app only `src/cli/`
//!   names clap, and the render path (`backend.rs` and what the command line and the
//!   viewer share) names neither the viewer, egui nor the command line.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The most lines a non-test source file may have.
const MAX_LINES: usize = 600;

/// The source folders of the crates: (crate root folder, its `src`).
const CRATES: &[&str] = &["src", "crates/shading-core/src", "crates/shading-gpu/src"];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// A file's text without its unit tests (a `#[cfg(test)]` module, by convention last).
fn without_tests(text: &str) -> &str {
    text.find("#[cfg(test)]\nmod tests")
        .map_or(text, |i| &text[..i])
}

/// The module path of a file under `src` (`viewer/windows/explain.rs` ->
/// `["viewer", "windows", "explain"]`; `lib.rs`, `main.rs` -> `[]`).
fn module_of(src: &Path, file: &Path) -> Vec<String> {
    let relative = file.strip_prefix(src).unwrap();
    let mut parts: Vec<String> = relative
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    let last = parts.pop().unwrap();
    let stem = last.trim_end_matches(".rs");
    if !matches!(stem, "mod" | "lib" | "main") {
        parts.push(stem.to_string());
    }
    parts
}

/// The child modules a file declares (`mod name;`, `pub mod name;`, `pub(crate) mod`).
fn child_modules(code: &str) -> Vec<String> {
    code.lines()
        .filter_map(|l| {
            let l = l.trim();
            let rest = l
                .strip_prefix("pub mod ")
                .or_else(|| l.strip_prefix("pub(crate) mod "))
                .or_else(|| l.strip_prefix("pub(super) mod "))
                .or_else(|| l.strip_prefix("mod "))?;
            rest.strip_suffix(';').map(str::to_string)
        })
        .collect()
}

/// Every path in `code` that starts with `crate::`, `super::`, `self::` or the name of a
/// child module (`children`, read as `self::name`), `use` groups (`{a, b::{c, d}}`)
/// expanded, as segments.
fn paths_in(code: &str, children: &[String]) -> Vec<Vec<String>> {
    let bytes = code.as_bytes();
    let mut heads: Vec<String> = ["crate", "super", "self"].map(String::from).to_vec();
    heads.extend(children.iter().cloned());
    let mut found = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let rest = &code[i..];
        let starts_word = i == 0
            || !(bytes[i - 1].is_ascii_alphanumeric()
                || bytes[i - 1] == b'_'
                || bytes[i - 1] == b':'
                || bytes[i - 1] == b'.');
        let head = heads
            .iter()
            .find(|h| rest.starts_with(h.as_str()) && rest[h.len()..].starts_with("::"));
        if let (true, Some(head)) = (starts_word, head) {
            let (paths, used) = parse_path(rest, head.len());
            for mut p in paths {
                p.insert(0, head.clone());
                if children.contains(head) {
                    p.insert(0, "self".into());
                }
                found.push(p);
            }
            i += used.max(1);
        } else {
            i += rest.chars().next().map_or(1, char::len_utf8);
        }
    }
    found
}

/// Parses `::a::b::{c, d::e}` at the start of `text[start..]` into its paths (segments
/// after the head), and how many bytes it took.
fn parse_path(text: &str, start: usize) -> (Vec<Vec<String>>, usize) {
    let mut i = start;
    let mut prefix = Vec::new();
    let bytes = text.as_bytes();
    while text[i..].starts_with("::") {
        i += 2;
        if text[i..].starts_with('{') {
            let (group, used) = parse_group(&text[i + 1..]);
            let paths = group
                .into_iter()
                .map(|tail| prefix.iter().cloned().chain(tail).collect())
                .collect();
            return (paths, i + 1 + used);
        }
        let len = text[i..]
            .bytes()
            .take_while(|b| b.is_ascii_alphanumeric() || *b == b'_')
            .count();
        if len == 0 {
            break;
        }
        prefix.push(text[i..i + len].to_string());
        i += len;
        if i >= bytes.len() {
            break;
        }
    }
    (vec![prefix], i)
}

/// Parses the inside of a `use` group up to its closing brace.
fn parse_group(text: &str) -> (Vec<Vec<String>>, usize) {
    let mut paths = Vec::new();
    let mut i = 0;
    loop {
        let skip = text[i..]
            .bytes()
            .take_while(|b| b.is_ascii_whitespace() || *b == b',')
            .count();
        i += skip;
        if i >= text.len() {
            return (paths, i);
        }
        if text[i..].starts_with('}') {
            return (paths, i + 1);
        }
        let len = text[i..]
            .bytes()
            .take_while(|b| b.is_ascii_alphanumeric() || *b == b'_' || *b == b'*')
            .count();
        let name = text[i..i + len].to_string();
        i += len;
        if text[i..].starts_with("::") {
            let (tails, used) = parse_path(&text[i..], 0);
            for tail in tails {
                paths.push(std::iter::once(name.clone()).chain(tail).collect());
            }
            i += used;
        } else {
            if !name.is_empty() && name != "self" && name != "*" {
                paths.push(vec![name]);
            } else {
                paths.push(Vec::new());
            }
            // ` as Alias`
            let end = text[i..].find([',', '}']).unwrap_or(text.len() - i);
            i += end;
        }
    }
}

/// What each module file re-exports (`pub use a::B;`): name -> the file that defines it.
type Reexports = BTreeMap<PathBuf, BTreeMap<String, PathBuf>>;

/// The file a path names, from the module `here`: the deepest module of the path that is
/// a file of the crate, or, where the next name is one that module re-exports, the file
/// that name comes from.
fn resolve(
    path: &[String],
    here: &[String],
    modules: &BTreeMap<Vec<String>, PathBuf>,
    reexports: &Reexports,
) -> Option<PathBuf> {
    let mut module: Vec<String> = match path.first()?.as_str() {
        "crate" => Vec::new(),
        _ => here.to_vec(),
    };
    let mut rest = &path[1..];
    if path[0] == "super" {
        module.pop();
        while rest.first().is_some_and(|s| s == "super") {
            module.pop();
            rest = &rest[1..];
        }
    }
    let mut best = modules.get(&module).cloned();
    for segment in rest {
        module.push(segment.clone());
        match modules.get(&module) {
            Some(file) => best = Some(file.clone()),
            None => {
                return best
                    .as_ref()
                    .and_then(|f| reexports.get(f))
                    .and_then(|r| r.get(segment))
                    .cloned()
                    .or(best);
            }
        }
    }
    best
}

/// A file's code without comments (doc links are not uses) and without its unit tests.
fn code_of(file: &Path) -> String {
    let text = std::fs::read_to_string(file).unwrap();
    without_tests(&text)
        .lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The `use ...` part of each `pub use` statement of `code`.
fn pub_uses(code: &str) -> Vec<&str> {
    let mut statements = Vec::new();
    for prefix in ["pub use ", "pub(crate) use ", "pub(super) use "] {
        let mut from = 0;
        while let Some(i) = code[from..].find(prefix) {
            let start = from + i + prefix.len() - "use ".len();
            let end = code[start..].find(';').map_or(code.len(), |e| start + e);
            statements.push(&code[start..end]);
            from = end;
        }
    }
    statements
}

/// The file-to-file uses of one crate.
fn crate_graph(src: &Path) -> BTreeMap<PathBuf, BTreeSet<PathBuf>> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let modules: BTreeMap<Vec<String>, PathBuf> = files
        .iter()
        .filter(|f| !f.ends_with("main.rs") || !src.join("lib.rs").exists())
        .map(|f| (module_of(src, f), f.clone()))
        .collect();
    let codes: Vec<(PathBuf, String, Vec<String>)> = files
        .iter()
        .map(|f| {
            let code = code_of(f);
            let children = child_modules(&code);
            (f.clone(), code, children)
        })
        .collect();
    // Re-exports, deepest files first, so that a re-export of a re-export finds the file
    // that defines the name.
    let mut by_depth: Vec<&(PathBuf, String, Vec<String>)> = codes.iter().collect();
    by_depth.sort_by_key(|(f, _, _)| std::cmp::Reverse(module_of(src, f).len()));
    let mut reexports = Reexports::new();
    for (file, code, children) in by_depth {
        let here = module_of(src, file);
        for statement in pub_uses(code) {
            for path in paths_in(statement, children) {
                let Some(name) = path.last().cloned() else {
                    continue;
                };
                if let Some(source) = resolve(&path, &here, &modules, &reexports) {
                    reexports
                        .entry(file.clone())
                        .or_default()
                        .insert(name, source);
                }
            }
        }
    }
    let mut graph = BTreeMap::new();
    for (file, code, children) in &codes {
        let here = module_of(src, file);
        let mut uses = BTreeSet::new();
        // A re-export is a module's facade, not a use by its code.
        let mut own = code.clone();
        for statement in pub_uses(code) {
            own = own.replacen(statement, "", 1);
        }
        for path in paths_in(&own, children) {
            if let Some(target) = resolve(&path, &here, &modules, &reexports)
                && &target != file
            {
                uses.insert(target);
            }
        }
        graph.insert(file.clone(), uses);
    }
    graph
}

/// The strongly connected components of more than one file (Tarjan's algorithm).
fn circles(graph: &BTreeMap<PathBuf, BTreeSet<PathBuf>>) -> Vec<Vec<PathBuf>> {
    struct Walk<'a> {
        graph: &'a BTreeMap<PathBuf, BTreeSet<PathBuf>>,
        index: BTreeMap<&'a PathBuf, usize>,
        low: BTreeMap<&'a PathBuf, usize>,
        stack: Vec<&'a PathBuf>,
        on_stack: BTreeSet<&'a PathBuf>,
        found: Vec<Vec<PathBuf>>,
    }
    impl<'a> Walk<'a> {
        fn visit(&mut self, v: &'a PathBuf) {
            let n = self.index.len();
            self.index.insert(v, n);
            self.low.insert(v, n);
            self.stack.push(v);
            self.on_stack.insert(v);
            for w in self.graph.get(v).into_iter().flatten() {
                if !self.index.contains_key(w) {
                    self.visit(w);
                    let low = self.low[v].min(self.low[w]);
                    self.low.insert(v, low);
                } else if self.on_stack.contains(w) {
                    let low = self.low[v].min(self.index[w]);
                    self.low.insert(v, low);
                }
            }
            if self.low[v] == self.index[v] {
                let mut component = Vec::new();
                while let Some(w) = self.stack.pop() {
                    self.on_stack.remove(w);
                    component.push(w.clone());
                    if w == v {
                        break;
                    }
                }
                if component.len() > 1 {
                    component.sort();
                    self.found.push(component);
                }
            }
        }
    }
    let mut walk = Walk {
        graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        found: Vec::new(),
    };
    for v in graph.keys() {
        if !walk.index.contains_key(v) {
            walk.visit(v);
        }
    }
    walk.found
}

fn short(path: &Path) -> String {
    path.strip_prefix(ROOT)
        .unwrap_or(path)
        .display()
        .to_string()
}

#[test]
fn no_import_circle_in_any_crate() {
    let mut report = Vec::new();
    for src in CRATES {
        let graph = crate_graph(&Path::new(ROOT).join(src));
        for component in circles(&graph) {
            let mut lines = vec![format!("a circle of {} files:", component.len())];
            for file in &component {
                let into: Vec<String> = graph[file]
                    .iter()
                    .filter(|t| component.contains(t))
                    .map(|t| short(t))
                    .collect();
                lines.push(format!("  {} uses {}", short(file), into.join(", ")));
            }
            report.push(lines.join("\n"));
        }
    }
    assert!(report.is_empty(), "{}", report.join("\n"));
}

/// The checker sees what it must: a circle made on purpose is found, through a `use`
/// group, a path in code and a child module named bare; a re-exported name counts as a
/// use of the file that defines it; unit tests and comments are not uses.
#[test]
fn the_circle_check_finds_a_circle() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path();
    let write = |name: &str, text: &str| {
        let path = src.join(name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    };
    write(
        "lib.rs",
        "pub mod viewer;\npub mod leaf;\npub use leaf::Leaf;\n",
    );
    write(
        "leaf.rs",
        "pub struct Leaf;\n// crate::viewer::App in a comment\n",
    );
    write(
        "viewer/mod.rs",
        "mod a;\nmod b;\nmod c;\nuse crate::Leaf;\npub struct App;\nfn g() { c::helper(); }\n",
    );
    write(
        "viewer/a.rs",
        "use super::{App, b::{Thing, other}};\npub struct A;\n",
    );
    write(
        "viewer/b.rs",
        "pub struct Thing;\nfn f() { let _ = super::a::A; }\n#[cfg(test)]\nmod tests { use super::super::App; }\n",
    );
    write("viewer/c.rs", "pub fn helper() { let _ = super::App; }\n");
    let graph = crate_graph(src);
    let name = |p: &PathBuf| p.strip_prefix(src).unwrap().display().to_string();
    let mut found: Vec<Vec<String>> = circles(&graph)
        .iter()
        .map(|c| c.iter().map(name).collect())
        .collect();
    found.sort();
    assert_eq!(
        found,
        [
            vec!["viewer/a.rs".to_string(), "viewer/b.rs".to_string()],
            vec!["viewer/c.rs".to_string(), "viewer/mod.rs".to_string()],
        ]
    );
    let uses = |f: &str| -> Vec<String> { graph[&src.join(f)].iter().map(name).collect() };
    assert_eq!(
        uses("viewer/mod.rs"),
        ["leaf.rs", "viewer/c.rs"],
        "through the re-export"
    );
    assert_eq!(
        uses("viewer/b.rs"),
        ["viewer/a.rs"],
        "its unit tests are not uses"
    );
    assert!(uses("leaf.rs").is_empty(), "comments are not uses");
}

#[test]
fn no_source_file_is_over_600_lines() {
    let mut long = Vec::new();
    for src in CRATES {
        let mut files = Vec::new();
        rust_files(&Path::new(ROOT).join(src), &mut files);
        for file in files {
            let text = std::fs::read_to_string(&file).unwrap();
            let lines = without_tests(&text).lines().count();
            if lines > MAX_LINES {
                long.push(format!("{} has {lines} lines", short(&file)));
            }
        }
    }
    assert!(
        long.is_empty(),
        "over {MAX_LINES} lines (tests excepted):\n{}",
        long.join("\n")
    );
}

#[test]
fn each_layer_names_only_what_is_below_it() {
    let forbidden: &[(&str, &[&str])] = &[
        (
            "crates/shading-core/src",
            &["wgpu::", "egui::", "eframe::", "shading_gpu::"],
        ),
        (
            "crates/shading-gpu/src",
            &["shadelab::", "egui::", "eframe::"],
        ),
    ];
    let mut found = Vec::new();
    for (src, names) in forbidden {
        let mut files = Vec::new();
        rust_files(&Path::new(ROOT).join(src), &mut files);
        for file in files {
            let text = std::fs::read_to_string(&file).unwrap();
            for name in *names {
                if text.contains(name) {
                    found.push(format!("{} names {name}", short(&file)));
                }
            }
        }
    }
    // The command line is the one place in the app that knows clap: the render path, the
    // viewer and the browser build take plain types.
    let mut files = Vec::new();
    rust_files(&Path::new(ROOT).join("src"), &mut files);
    let cli = Path::new(ROOT).join("src/cli");
    for file in files.iter().filter(|f| !f.starts_with(&cli)) {
        let text = std::fs::read_to_string(file).unwrap();
        if text.contains("clap::") || text.contains("use clap") {
            found.push(format!("{} names clap (only src/cli/ may)", short(file)));
        }
    }
    // The render path and what the command line and the viewer share know neither: they
    // could be a crate of their own (as re_renderer is rerun's) without a change.
    let shared = [
        "src/backend.rs",
        "src/compose.rs",
        "src/png_file.rs",
        "src/atomic_file.rs",
        "src/text.rs",
        "src/palette.rs",
        "src/explain.rs",
        "src/animate",
        "src/lab",
        "src/bench",
    ];
    for file in files.iter().filter(|f| {
        shared
            .iter()
            .any(|s| f.starts_with(Path::new(ROOT).join(s)))
    }) {
        let text = std::fs::read_to_string(file).unwrap();
        for name in ["egui::", "eframe::", "crate::viewer", "crate::cli"] {
            if text.contains(name) {
                found.push(format!(
                    "{} names {name} (the render path knows no UI)",
                    short(file)
                ));
            }
        }
    }
    assert!(found.is_empty(), "{}", found.join("\n"));
}
