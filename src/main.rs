//! The `peristome` command line.

use std::process::ExitCode;

use clap::Parser;

mod cli;

/// Lets go of the output folders' locks however `main` ends (a panic too).
struct Release;

impl Drop for Release {
    fn drop(&mut self) {
        peristome::output::release_all();
    }
}

fn main() -> ExitCode {
    // Rust ignores SIGPIPE, so `peristome ... | head` would panic in `println!` once `head`
    // has gone; restore the default, under which the process ends quietly as other Unix tools
    // do (an output folder's lock left behind is taken over by the next run, with a note).
    #[cfg(unix)]
    // SAFETY: called first in main, before any other thread exists; SIG_DFL is a valid action.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let args = cli::Cli::parse();
    let release = Release;
    let result = cli::run(args);
    drop(release);
    match result {
        // A server (tune) ends with Ctrl-C or SIGTERM.
        Ok(()) if cli::interrupted() && cli::is_serving() => {
            eprintln!("stopped");
            ExitCode::SUCCESS
        }
        // Ctrl-C or SIGTERM while the outputs were being written: each file was finished
        // whole, but the run does not report success.
        Ok(()) if cli::interrupted() => {
            eprintln!(
                "interrupted (Ctrl-C or SIGTERM) at the end of the run: the outputs were \
                 written whole before stopping, but the run is reported as interrupted"
            );
            ExitCode::from(130)
        }
        Ok(()) => ExitCode::SUCCESS,
        // A fit that ended short of its targets: the report was printed.
        Err(e) if e.downcast_ref::<peristome::study::fit::NotMet>().is_some() => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            // 128 + SIGINT, as shells report a run stopped by Ctrl-C.
            ExitCode::from(if cli::interrupted() { 130 } else { 2 })
        }
    }
}
