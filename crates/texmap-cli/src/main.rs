//! `texmap`: render, compare and measure texture-space surface-detail and
//! shadow techniques.

mod args;
mod cmd;
mod view;

use clap::{Parser, Subcommand};
use std::ffi::OsString;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "texmap",
    version,
    about = "Texture-space surface detail and shadow mapping, measured against ground truth"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
#[allow(clippy::large_enum_variant)] // parsed once per run
enum Command {
    /// Render one image of a scene with one technique.
    Render(cmd::render::RenderArgs),
    /// Render every technique on every built-in scene, with an HTML index and a report.
    Gallery(cmd::gallery::GalleryArgs),
    /// Measure techniques against ground truth.
    #[command(subcommand)]
    Eval(cmd::eval::EvalCommand),
    /// Print the adapter, backend, features and limits.
    Info(cmd::info::InfoArgs),
    /// CPU bakers.
    #[command(subcommand)]
    Bake(cmd::bake::BakeCommand),
    /// Frame cost pass by pass (GPU timestamps), two configurations
    /// interleaved, and the bakers' times.
    Bench(cmd::bench::BenchArgs),
    /// Every technique live in a window: panels, split-screen comparison,
    /// debug views and per-pass GPU times.
    View(view::ViewArgs),
}

fn main() -> ExitCode {
    quiet_display_probe();
    env_logger::Builder::from_env(
        env_logger::Env::default().default_filter_or("warn,wgpu_hal::gles::egl=off"),
    )
    .format_timestamp(None)
    .init();
    let cli = match Cli::try_parse_from(join_negative_values(std::env::args_os())) {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            let msg = e.to_string();
            let mut lines = msg.lines().map(str::trim).filter(|l| !l.is_empty());
            let mut first = lines
                .next()
                .unwrap_or("bad arguments")
                .trim_start_matches("error: ")
                .to_string();
            // "the following required arguments were not provided:" names
            // them on the next line.
            if first.ends_with(':') {
                if let Some(next) = lines.next() {
                    first = format!("{first} {next}");
                }
            }
            eprintln!("error: {first} (see texmap --help)");
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Render(a) => cmd::render::run(a),
        Command::Gallery(a) => cmd::gallery::run(a),
        Command::Eval(c) => cmd::eval::run(c),
        Command::Info(a) => cmd::info::run(a),
        Command::Bake(c) => cmd::bake::run(c),
        Command::Bench(a) => cmd::bench::run(a),
        Command::View(a) => view::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", one_line(&e));
            let no_adapter = e
                .downcast_ref::<texmap::Error>()
                .is_some_and(|e| matches!(e, texmap::Error::NoAdapter(_)))
                || e.downcast_ref::<view::NoDisplay>().is_some();
            ExitCode::from(if no_adapter { 2 } else { 1 })
        }
    }
}

/// `--light -0.4,-0.6,-0.7` or `--scale -1`: clap reads a value that starts
/// with `-` as a flag ("unexpected argument '-1'"). Rewrites `--opt -<digit>…`
/// and `--opt -.…` as `--opt=-…`, so that the value reaches its parser, which
/// accepts it or says what is wrong with it. Nothing after `--` is touched.
fn join_negative_values(args: impl IntoIterator<Item = OsString>) -> Vec<OsString> {
    let mut out: Vec<OsString> = Vec::new();
    let mut after_long = false; // the previous argument is a `--long` without `=`
    let mut escaped = false; // `--` seen
    for arg in args {
        let s = arg.to_str().unwrap_or_default().to_string();
        let negative = s.len() > 1
            && s.starts_with('-')
            && s[1..].starts_with(|c: char| c.is_ascii_digit() || c == '.');
        if !escaped && after_long && negative {
            if let Some(prev) = out.last_mut() {
                prev.push("=");
                prev.push(&arg);
                after_long = false;
                continue;
            }
        }
        escaped |= s == "--";
        after_long = !escaped && s.len() > 2 && s.starts_with("--") && !s.contains('=');
        out.push(arg);
    }
    out
}

/// The error and its causes on one line, each cause once: a cause whose text
/// the message already holds (as `texmap::Error::Io` holds its `io::Error`)
/// is not repeated.
fn one_line(e: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in e.chain() {
        let s = cause.to_string();
        if line.contains(s.as_str()) {
            continue;
        }
        if !line.is_empty() {
            line.push_str(": ");
        }
        line.push_str(&s);
    }
    line.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Without a display server, the graphics stack's Wayland probe prints
/// "error: XDG_RUNTIME_DIR is invalid" to stderr. texmap is headless and
/// needs no display, so point the probe at an empty directory instead.
fn quiet_display_probe() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none()
        && std::env::var_os("WAYLAND_DISPLAY").is_none()
    {
        let dir = std::env::temp_dir().join("texmap-xdg-runtime");
        if std::fs::create_dir_all(&dir).is_ok() {
            #[cfg(unix)]
            {
                use std::os::unix::fs::PermissionsExt;
                let _ = std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700));
            }
            // Single-threaded here: no other thread reads the environment yet.
            std::env::set_var("XDG_RUNTIME_DIR", &dir);
        }
    }
}
