//! The report names user-supplied things (a mesh file's stem becomes the
//! tablet's name); markup in them must reach the page as text, never as an
//! element or an attribute. The page is read back with a tag scanner.

use std::path::Path;
use std::process::Command;

fn pancoat(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_pancoat"))
        .args(args)
        .output()
        .expect("pancoat runs")
}

/// One start tag of the page: its name and its attributes' names and values.
#[derive(Debug)]
struct Tag {
    name: String,
    attributes: Vec<(String, String)>,
}

/// The start tags of `html`, with the content of `<script>` and `<style>`
/// elements skipped (as a browser's tokenizer does).
fn start_tags(html: &str) -> Vec<Tag> {
    let bytes = html.as_bytes();
    let mut tags = Vec::new();
    let mut i = 0;
    while let Some(offset) = html[i..].find('<') {
        i += offset + 1;
        if !bytes.get(i).is_some_and(u8::is_ascii_alphabetic) {
            continue;
        }
        let name_end = html[i..]
            .find(|c: char| c.is_whitespace() || c == '>' || c == '/')
            .map_or(html.len(), |e| i + e);
        let name = html[i..name_end].to_ascii_lowercase();
        let mut attributes = Vec::new();
        let mut j = name_end;
        loop {
            while bytes
                .get(j)
                .is_some_and(|b| b.is_ascii_whitespace() || *b == b'/')
            {
                j += 1;
            }
            match bytes.get(j) {
                None => break,
                Some(b'>') => {
                    j += 1;
                    break;
                }
                _ => {}
            }
            let key_end = html[j..]
                .find(|c: char| c.is_whitespace() || c == '=' || c == '>')
                .map_or(html.len(), |e| j + e);
            let key = html[j..key_end].to_ascii_lowercase();
            j = key_end;
            let mut value = String::new();
            if bytes.get(j) == Some(&b'=') {
                j += 1;
                let quote = bytes[j];
                if quote == b'"' || quote == b'\'' {
                    let end = html[j + 1..]
                        .find(quote as char)
                        .map_or(html.len(), |e| j + 1 + e);
                    value = html[j + 1..end].to_string();
                    j = end + 1;
                } else {
                    let end = html[j..]
                        .find(|c: char| c.is_whitespace() || c == '>')
                        .map_or(html.len(), |e| j + e);
                    value = html[j..end].to_string();
                    j = end;
                }
            }
            attributes.push((key, value));
        }
        i = j;
        if name == "script" || name == "style" {
            let close = format!("</{name}");
            i = html[i..].find(&close).map_or(html.len(), |e| i + e);
        }
        tags.push(Tag { name, attributes });
    }
    tags
}

#[test]
fn the_tag_scanner_sees_injected_markup() {
    // The reference for the test below: unescaped, the names are elements.
    let page = "<p>x\"><img src=x onerror=alert(2)></p><script>if (a < b) {}</script><b>";
    let tags = start_tags(page);
    let names: Vec<&str> = tags.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(names, ["p", "img", "script", "b"]);
    assert!(tags[1].attributes.iter().any(|(k, _)| k == "onerror"));
}

fn run_with_mesh(dir: &Path, file_name: &str) -> String {
    let mesh = dir.join(file_name);
    let export = pancoat(&[
        "shapes",
        "export",
        "flat",
        "--format",
        "stl",
        "--out",
        mesh.to_str().expect("utf-8 path"),
    ]);
    assert!(
        export.status.success(),
        "{}",
        String::from_utf8_lossy(&export.stderr)
    );
    let config = dir.join("study.toml");
    std::fs::write(
        &config,
        format!("[tablets]\nmesh_file = '{file_name}'\ncount = 30\n[dem]\nduration_s = 0.1\n"),
    )
    .expect("config written");
    let out = dir.join("out");
    let run = pancoat(&[
        "run",
        config.to_str().expect("utf-8 path"),
        "--out",
        out.to_str().expect("utf-8 path"),
        "--quiet",
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    std::fs::read_to_string(out.join("report.html")).expect("report")
}

#[test]
fn markup_in_mesh_file_names_stays_text() {
    let dir = std::env::temp_dir().join(format!("pancoat-escaping-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    for (file_name, shown) in [
        ("<script>alert(1).stl", "&lt;script&gt;alert(1)"),
        (
            "x\"><img src=x onerror=alert(2)>.stl",
            "x&quot;&gt;&lt;img src=x onerror=alert(2)&gt;",
        ),
    ] {
        let html = run_with_mesh(&dir, file_name);
        assert!(
            html.contains(shown),
            "{file_name}: the name is not shown as text"
        );
        let tags = start_tags(&html);
        let scripts = tags.iter().filter(|t| t.name == "script").count();
        assert_eq!(scripts, 1, "{file_name}: only the render check is a script");
        for tag in &tags {
            for (key, value) in &tag.attributes {
                assert!(!key.starts_with("on"), "{file_name}: <{} {key}>", tag.name);
                if tag.name == "img" && key == "src" {
                    assert!(
                        value.starts_with("data:image/png;base64,"),
                        "{file_name}: img src {value}"
                    );
                }
            }
        }
        let _ = std::fs::remove_dir_all(dir.join("out"));
    }
    let _ = std::fs::remove_dir_all(&dir);
}
