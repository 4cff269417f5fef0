//! The audit's page (`--html`) in headless Chromium: it loads without console messages, holds
//! all 14 rows of both layouts, every plot has drawn a series, and a screenshot is made; pages
//! with a row removed, an empty plot, a console error or nothing to see fail the same checks.
//! Beside it, the README's screenshot (`verify/docs/audit-page.png`) is checked to be of the
//! page as it is now, by the sha256 of the page's text recorded beside it.
//!
//! Without a browser these tests fail, saying what to install: they never pass without one.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use quatspec_verify::{audit, html, Options};

/// Random cases per check of the page the browser checks: few, for speed.
const CASES: usize = 100;
/// The window of every load and screenshot.
const WINDOW: &str = "--window-size=1280,1600";
/// The README's screenshot and the sha256 of the page text it was taken from.
const SHOT: &str = "docs/audit-page.png";
const SHOT_SHA: &str = "docs/audit-page.sha256";
/// The environment variable that makes the screenshot test regenerate both files.
const REGENERATE: &str = "QUATSPEC_REGENERATE_SCREENSHOT";
const REGENERATE_COMMAND: &str = "QUATSPEC_REGENERATE_SCREENSHOT=1 cargo test -p \
                                  quatspec-verify --test html_browser the_readme_screenshot";

fn page_with(cases: usize) -> String {
    let spec = quatspec_core::project_spec().expect("the project's spec");
    let opts = Options {
        cases,
        ..Options::default()
    };
    html::page(&spec, &audit(&spec, &opts), None)
}

fn page() -> &'static str {
    static PAGE: OnceLock<String> = OnceLock::new();
    PAGE.get_or_init(|| page_with(CASES))
}

fn chromium() -> PathBuf {
    if let Some(p) = std::env::var_os("QUATSPEC_CHROMIUM") {
        return PathBuf::from(p);
    }
    let path = std::env::var_os("PATH").unwrap_or_default();
    for dir in std::env::split_paths(&path) {
        for name in ["chromium", "chromium-browser", "google-chrome"] {
            let p = dir.join(name);
            if p.is_file() {
                return p;
            }
        }
    }
    panic!(
        "NO BROWSER: the page's browser test needs headless Chromium. Install Debian's \
         `chromium` (`apt-get install -y chromium`, as .ci/run does) or set QUATSPEC_CHROMIUM \
         to a Chromium binary. This test does not pass without one."
    );
}

/// Runs headless Chromium on a file with extra arguments: its stdout and stderr.
fn chromium_on(file: &Path, extra: &[String]) -> (String, String) {
    let url = format!("file://{}", file.display());
    let mut child = Command::new(chromium())
        .args(["--headless", "--no-sandbox", "--disable-gpu", WINDOW])
        .args(extra)
        .arg(&url)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("chromium starts");
    let mut out = child.stdout.take().expect("stdout");
    let mut err = child.stderr.take().expect("stderr");
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = out.read_to_string(&mut s);
        s
    });
    let err_reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = err.read_to_string(&mut s);
        s
    });
    let start = Instant::now();
    loop {
        if child.try_wait().expect("wait").is_some() {
            break;
        }
        if start.elapsed() > Duration::from_secs(120) {
            let _ = child.kill();
            panic!("chromium did not finish {url} within 120 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    (
        reader.join().expect("stdout reader"),
        err_reader.join().expect("stderr reader"),
    )
}

fn write(name: &str, text: &str) -> PathBuf {
    let p = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::write(&p, text).expect("write the page");
    p
}

/// What is wrong with a page as Chromium loaded it: its DOM (`--dump-dom`) and the console
/// messages it logged (`--enable-logging=stderr --v=1`: lines with `:CONSOLE`).
fn problems(file: &Path) -> Vec<String> {
    let (dom, log) = chromium_on(
        file,
        &[
            "--enable-logging=stderr".into(),
            "--v=1".into(),
            "--dump-dom".into(),
        ],
    );
    let mut out: Vec<String> = log
        .lines()
        .filter(|l| l.contains(":CONSOLE"))
        .map(|l| format!("console: {l}"))
        .collect();
    if !dom.contains("</html>") {
        out.push(format!("no DOM came back ({} bytes)", dom.len()));
    }
    for layout in ["sv", "vs"] {
        for row in 1..=14 {
            if !dom.contains(&format!("id=\"row-{layout}-{row}\"")) {
                out.push(format!(
                    "row {row} of layout {layout} (row-{layout}-{row}) is missing"
                ));
            }
        }
    }
    let figures = dom.matches("<figure id=\"plot-").count();
    let svgs: Vec<&str> = dom
        .split("<svg")
        .skip(1)
        .map(|s| s.split("</svg>").next().unwrap_or(""))
        .collect();
    if figures == 0 || svgs.len() != figures {
        out.push(format!("{figures} plot figures but {} SVGs", svgs.len()));
    }
    for (i, svg) in svgs.iter().enumerate() {
        if !svg.contains("<title>") {
            out.push(format!("SVG {i} has no <title>"));
        }
        if !drawn(svg) {
            out.push(format!("SVG {i} has drawn no series (no coloured line)"));
        }
    }
    out
}

/// Whether an SVG has a line of a series: a polyline or path with at least two points, whose
/// stroke is a colour (the axes and the grid are black or grey, r = g = b).
fn drawn(svg: &str) -> bool {
    svg.split('<').any(|tag| {
        let is_line = tag.starts_with("polyline ") || tag.starts_with("path ");
        let attr = |name: &str| {
            let key = format!(" {name}=\"");
            tag.find(&key).map(|i| {
                let rest = &tag[i + key.len()..];
                rest[..rest.find('"').unwrap_or(rest.len())].to_string()
            })
        };
        let coloured = attr("stroke").is_some_and(|c| {
            let c = c.trim_start_matches('#').to_ascii_lowercase();
            c.len() == 6 && !(c[0..2] == c[2..4] && c[2..4] == c[4..6])
        });
        let points = attr("points")
            .or_else(|| attr("d"))
            .map_or(0, |p| p.split_whitespace().count());
        is_line && coloured && points >= 2
    })
}

/// A screenshot of the page: the PNG's bytes.
fn screenshot(file: &Path, png: &Path) -> Vec<u8> {
    let _ = std::fs::remove_file(png);
    chromium_on(file, &[format!("--screenshot={}", png.display())]);
    std::fs::read(png).unwrap_or_default()
}

/// Whether a screenshot shows something: a PNG, larger than a window of one colour.
fn shows_something(png: &[u8]) -> bool {
    png.starts_with(b"\x89PNG\r\n\x1a\n") && png.len() > 30_000
}

#[test]
fn the_page_renders_with_every_row_and_every_plot() {
    let file = write("audit.html", page());
    let found = problems(&file);
    assert!(found.is_empty(), "{found:#?}");
    let png = screenshot(&file, &file.with_extension("png"));
    assert!(shows_something(&png), "screenshot of {} bytes", png.len());
}

#[test]
fn pages_with_a_row_missing_an_empty_plot_or_a_console_error_fail() {
    let p = page();
    // Row 7 of layout vs cut out.
    let start = p.find("<section id=\"row-vs-7\"").expect("row vs 7");
    let end = p.find("<section id=\"row-vs-8\"").expect("row vs 8");
    let no_row = format!("{}{}", &p[..start], &p[end..]);
    let found = problems(&write("mutant-row.html", &no_row));
    assert!(
        found.iter().any(|f| f.contains("row-vs-7")) && found.len() == 1,
        "{found:#?}"
    );
    // The first plot's series removed: its coloured polylines turned grey.
    let first = p.find("<svg").expect("an SVG");
    let close = first + p[first..].find("</svg>").expect("its end");
    let mut svg = p[first..close].to_string();
    for c in ["#C41E3A", "#EB8921", "#1950BE", "#28A0AA"] {
        svg = svg.replace(&format!("stroke=\"{c}\""), "stroke=\"#808080\"");
        svg = svg.replace(
            &format!("stroke=\"{}\"", c.to_ascii_lowercase()),
            "stroke=\"#808080\"",
        );
    }
    let empty_plot = format!("{}{svg}{}", &p[..first], &p[close..]);
    let found = problems(&write("mutant-plot.html", &empty_plot));
    assert!(
        found
            .iter()
            .any(|f| f.contains("SVG 0 has drawn no series"))
            && found.len() == 1,
        "{found:#?}"
    );
    // A script that logs an error.
    let noisy = p.replace(
        "</body>",
        "<script>console.error(\"a mutant's error\")</script></body>",
    );
    let found = problems(&write("mutant-console.html", &noisy));
    assert!(
        found.iter().any(|f| f.contains("a mutant's error")),
        "{found:#?}"
    );
    // Nothing to see: the screenshot of an empty page is refused.
    let blank = write(
        "mutant-blank.html",
        "<!DOCTYPE html><html><body></body></html>",
    );
    let png = screenshot(&blank, &blank.with_extension("png"));
    assert!(!shows_something(&png), "{} bytes", png.len());
}

fn sha256(text: &str) -> String {
    quatspec_core::sha256::sha256_hex(text.as_bytes())
}

/// Why a recorded screenshot is stale for a page, or `None` where it is current.
fn stale(recorded: Option<&str>, page: &str) -> Option<String> {
    let now = sha256(page);
    match recorded.map(str::trim) {
        Some(r) if r == now => None,
        Some(r) => Some(format!(
            "the README's screenshot {SHOT} is of a page with sha256 {r}, the page is now \
             {now}: regenerate both with\n  {REGENERATE_COMMAND}"
        )),
        None => Some(format!(
            "{SHOT_SHA} is missing: make the screenshot with\n  {REGENERATE_COMMAND}"
        )),
    }
}

/// The README's screenshot is of the page with the default options (`--html FILE`), and the
/// sha256 of that page's text is recorded beside it: a page that changed fails here with the
/// command that regenerates both (the pixels may differ between machines, the text does not).
#[test]
fn the_readme_screenshot_is_of_the_page_as_it_is() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let page = page_with(Options::default().cases);
    if std::env::var_os(REGENERATE).is_some() {
        let file = write("audit-default.html", &page);
        let png = screenshot(&file, &dir.join(SHOT));
        assert!(shows_something(&png), "screenshot of {} bytes", png.len());
        std::fs::write(dir.join(SHOT_SHA), format!("{}\n", sha256(&page))).expect("write");
    }
    let recorded = std::fs::read_to_string(dir.join(SHOT_SHA)).ok();
    if let Some(why) = stale(recorded.as_deref(), &page) {
        panic!("{why}");
    }
    let png = std::fs::read(dir.join(SHOT)).unwrap_or_default();
    assert!(shows_something(&png), "{SHOT}: {} bytes", png.len());
    // A page of one more character is not the one recorded.
    assert!(stale(recorded.as_deref(), &format!("{page} ")).is_some());
}
