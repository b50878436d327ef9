//! The `pelage` binary: parses the command line and hands it to the library of subcommands.

fn main() -> std::process::ExitCode {
    pelage::main_with_args(std::env::args_os())
}
