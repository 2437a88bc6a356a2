use clap::Parser;
use std::io::Write;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use vtb::app::EXIT_USAGE;

/// Whether the process started with its stdout closed (`vtb run ... --json >&-`). Rust's
/// runtime gives a closed standard descriptor `/dev/null` before `main` runs, after which
/// a closed stdout cannot be told from `> /dev/null`; a constructor sees it first.
static STDOUT_WAS_CLOSED: AtomicBool = AtomicBool::new(false);

#[cfg(target_os = "linux")]
#[used]
// SAFETY: a constructor in `.init_array` runs once, before `main` and before any thread;
// it only asks the kernel about a descriptor and stores a flag.
#[unsafe(link_section = ".init_array")]
static NOTE_CLOSED_STDOUT: extern "C" fn() = note_closed_stdout;

#[cfg(target_os = "linux")]
extern "C" fn note_closed_stdout() {
    // SAFETY: `fcntl(F_GETFD)` on a descriptor number reads its flags, or fails with EBADF.
    let closed = unsafe { libc::fcntl(libc::STDOUT_FILENO, libc::F_GETFD) } == -1;
    STDOUT_WAS_CLOSED.store(closed, Ordering::Relaxed);
}

fn main() -> ExitCode {
    // Rust ignores SIGPIPE, so printing into a pipe whose reader has gone (`vtb run
    // --dry-run | head`) would panic; with the default action the process ends quietly,
    // as other command-line tools do. Files are not pipes: a run's writes are unaffected.
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = match vtb::cli::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version are not errors; a bad argument is exit 2, and with --json
            // its document too.
            if e.use_stderr() && std::env::args().any(|a| a == "--json") {
                let _ = e.print();
                println!("{}", vtb::report::verdict::error_json(&e.to_string(), EXIT_USAGE));
                return ExitCode::from(EXIT_USAGE);
            }
            e.exit();
        }
    };
    let json = cli.command.wants_json();
    if json && STDOUT_WAS_CLOSED.load(Ordering::Relaxed) {
        eprintln!("error: stdout is closed, so the --json verdict would be lost: give it a file or a pipe");
        return ExitCode::from(EXIT_USAGE);
    }
    match vtb::app::execute(cli.command) {
        Ok(code) => code,
        Err(e) => {
            // A failed case or a bound is an exit code of its own (1, 3), returned as Ok;
            // every error is the input's or the system's: usage, invalid input, I/O (2).
            eprintln!("error: {e:#}");
            if json {
                // A stdout that cannot take it has been said on stderr already.
                let mut out = std::io::stdout().lock();
                let _ = writeln!(out, "{}", vtb::report::verdict::error_json(&format!("{e:#}"), EXIT_USAGE));
                let _ = out.flush();
            }
            ExitCode::from(EXIT_USAGE)
        }
    }
}
