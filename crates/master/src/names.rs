//! Did-you-mean suggestions for a mistyped name (a component, a variable, a parameter set, a
//! system, a `--variables` pattern): the one rule the command line and the Python module both
//! print, so a name misspelt in either gets the same answer.

use vifs_modeldescription::ModelDescription;

/// The most suggestions one message carries.
const MOST: usize = 3;

/// The names among `candidates` nearest `name`: those at the least distance, in order (at most
/// three; none when nothing is near). The distance is the optimal string alignment distance
/// (edits, each an insertion, a deletion, a substitution or a swap of two neighbours: `lenght` is
/// one from `length`), case aside; near is at most a third of the name's length and at least
/// one: a typo or two in a long name, one in a short one, never a different word. Where no name
/// is near, those the name begins, in order (of three characters or more: `cmd.freq` for
/// `cmd.frequency`).
pub fn nearest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Vec<&'a str> {
    let name = name.to_lowercase();
    let most = (name.chars().count() / 3).max(1);
    let candidates: Vec<&str> = candidates.into_iter().collect();
    let mut near: Vec<(usize, &str)> = candidates
        .iter()
        .map(|&c| (strsim::osa_distance(&name, &c.to_lowercase()), c))
        .filter(|&(d, _)| d <= most)
        .collect();
    if near.is_empty() && name.chars().count() >= 3 {
        let begun = candidates
            .iter()
            .filter(|c| c.to_lowercase().starts_with(&name));
        near = begun.map(|&c| (0, c)).collect();
    }
    near.sort();
    near.dedup();
    let least = near.first().map(|&(d, _)| d);
    near.into_iter()
        .take_while(|&(d, _)| Some(d) == least)
        .take(MOST)
        .map(|(_, c)| c)
        .collect()
}

/// ` (did you mean a, b or c?)` with the names [`nearest`] `name`, or nothing: to append to the
/// message that refuses `name`.
pub fn did_you_mean<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    match nearest(name, candidates).as_slice() {
        [] => String::new(),
        [one] => format!(" (did you mean {one}?)"),
        [first @ .., last] => format!(" (did you mean {} or {last}?)", first.join(", ")),
    }
}

/// `{component} has no variable {variable}`, with the component's nearest variables as
/// `component.variable` names.
pub fn no_variable(component: &str, variable: &str, md: &ModelDescription) -> String {
    let named = |v: &str| format!("{component}.{v}");
    let names: Vec<String> = md.variables.iter().map(|v| named(&v.name)).collect();
    format!(
        "{component} has no variable {variable}{}",
        did_you_mean(&named(variable), names.iter().map(String::as_str))
    )
}

/// `no component {component}`, with the nearest of the system's `components` or, where none is
/// near, all of them (a system has a few).
pub fn no_component<'a>(component: &str, components: impl IntoIterator<Item = &'a str>) -> String {
    let components: Vec<&str> = components.into_iter().collect();
    match did_you_mean(component, components.iter().copied()) {
        near if near.is_empty() => format!(
            "no component {component} (components: {})",
            components.join(", ")
        ),
        near => format!("no component {component}{near}"),
    }
}

/// `no component {component}` of `target` (`component.variable`), with the nearest components,
/// else (a misspelt fact) the nearest facts, else the components and `hint`.
pub fn no_component_nor_fact(
    target: &str,
    components: &[&str],
    facts: &[&str],
    hint: &str,
) -> String {
    let component = target.split_once('.').map_or(target, |(c, _)| c);
    let near_component = did_you_mean(component, components.iter().copied());
    let near_fact = did_you_mean(target, facts.iter().copied());
    if !near_component.is_empty() {
        format!("no component {component}{near_component}")
    } else if !near_fact.is_empty() {
        format!("no component {component}, nor a fact {target}{near_fact}")
    } else {
        format!(
            "{}{hint}",
            no_component(component, components.iter().copied())
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const VARIABLES: [&str; 5] = [
        "aero.wing.length",
        "aero.wing.chord",
        "aero.air.density",
        "body.mass",
        "body.length",
    ];

    #[test]
    fn a_swapped_pair_of_letters_is_one_edit() {
        assert_eq!(nearest("aero.wing.lenght", VARIABLES), ["aero.wing.length"]);
        assert_eq!(
            did_you_mean("aero.wing.lenght", VARIABLES),
            " (did you mean aero.wing.length?)"
        );
    }

    #[test]
    fn case_aside_and_nearest_first() {
        assert_eq!(nearest("mfi", ["RoboBee", "MFI", "Drosophila"]), ["MFI"]);
        // the nearest alone, not the next nearest
        let body = ["body.width", "body.length", "body.mass"];
        assert_eq!(nearest("body.lenth", body), ["body.length"]);
        assert_eq!(
            did_you_mean("body.positon.*", ["body.position.x", "body.position.y"]),
            " (did you mean body.position.x or body.position.y?)"
        );
    }

    #[test]
    fn a_different_word_gets_no_suggestion() {
        assert!(nearest("thrust", VARIABLES).is_empty());
        assert_eq!(did_you_mean("wind", ["aero", "body"]), "");
        // one edit in a short name, never two
        assert_eq!(nearest("tunel", ["tunnel", "hover"]), ["tunnel"]);
        assert!(nearest("hovr", ["tunnel", "free_flight"]).is_empty());
    }

    #[test]
    fn an_abbreviation_gets_the_names_it_begins() {
        let commands = ["cmd.frequency", "cmd.amplitude", "cmd.offset"];
        assert_eq!(nearest("cmd.freq", commands), ["cmd.frequency"]);
        assert_eq!(nearest("CMD.AMP", commands), ["cmd.amplitude"]);
        // every name it begins, not only the shortest
        let left = ["cmd.left.offset", "cmd.left.amplitude", "cmd.right.offset"];
        assert_eq!(
            nearest("cmd.left", left),
            ["cmd.left.amplitude", "cmd.left.offset"]
        );
        // too short to abbreviate anything
        assert!(nearest("cm", ["cmd.frequency"]).is_empty());
    }

    #[test]
    fn at_most_three() {
        let many = ["ab1", "ab2", "ab3", "ab4"];
        assert_eq!(nearest("ab", many), ["ab1", "ab2", "ab3"]);
        assert_eq!(did_you_mean("ab", many), " (did you mean ab1, ab2 or ab3?)");
    }
}
