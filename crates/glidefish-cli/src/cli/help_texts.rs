//! Every argument of every command has a description, and every argument that takes a value
//! shows an example of one (issue 15, defect 8): "e.g." or a `quoted value` in its help, a
//! default value (clap's, or "[default: …]" in the text), or the closed list of its possible
//! values.

use clap::CommandFactory;

use super::Cli;

/// (command path, argument id, what is missing) for every argument of `cmd` and its subcommands.
fn missing(cmd: &clap::Command, path: &str, out: &mut Vec<String>) {
    for arg in cmd.get_arguments() {
        let id = arg.get_id().as_str();
        if id == "help" || id == "version" {
            continue;
        }
        let help = arg.get_help().map(|h| h.to_string()).unwrap_or_default();
        let long = arg.get_long_help().map(|h| h.to_string()).unwrap_or_default();
        let text = format!("{help} {long}");
        if text.trim().is_empty() {
            out.push(format!("{path} {id}: no help text"));
            continue;
        }
        let takes_value = arg.get_action().takes_values();
        let example = text.contains("e.g.")
            || text.contains("[default: ")
            || text.contains('`')
            || !arg.get_default_values().is_empty()
            || !arg.get_possible_values().is_empty();
        if takes_value && !example {
            out.push(format!("{path} {id}: no example (\"e.g.\", a `value`, a default or possible values)"));
        }
    }
    for sub in cmd.get_subcommands() {
        if sub.get_name() == "help" {
            continue;
        }
        missing(sub, &format!("{path} {}", sub.get_name()), out);
    }
}

#[test]
fn every_argument_has_a_description_with_an_example() {
    let mut out = Vec::new();
    missing(&Cli::command(), "glidefish", &mut out);
    assert!(out.is_empty(), "{} arguments without help or example:\n{}", out.len(), out.join("\n"));
}
