//! The subcommands' results on stdout. When the reader has gone (`cpg-biped … | head`) the
//! program ends quietly with success, as a writer killed by SIGPIPE would, instead of
//! panicking as `println!` does; any other write error ends it with exit status 2.

use std::io::{self, Write};

/// Writes one line to stdout; see the module documentation for a failed write.
pub fn line(text: std::fmt::Arguments) {
    if let Err(e) = writeln!(io::stdout().lock(), "{text}") {
        if e.kind() == io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: writing to stdout: {e}");
        std::process::exit(2);
    }
}

/// Writes one line to stderr, for notes beside the results; a failed write is ignored.
pub fn note(text: std::fmt::Arguments) {
    let _ = writeln!(io::stderr().lock(), "{text}");
}

/// `println!` through [`line()`].
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::output::line(format_args!($($arg)*))
    };
}
