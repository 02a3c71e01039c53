//! The key of the value at a byte span of a case file, so that a TOML type error names the
//! user's key (`fem.speed`, `soil.layers[2].thickness`) and not only a line and column, and
//! a choice the core's types do not know reads as every other bad value
//! (`fem.base = "foo": must be "fixed" or "absorbing"`).

use std::ops::Range;

use anyhow::anyhow;
use toml_edit::{ImDocument, Item, Table, Value};

/// The error of a case file `text` that does not deserialise: the key of the value it is
/// about (where the span tells it) and the message; a name outside a choice (serde's "unknown
/// variant") as `key = "name": must be "a" or "b"`.
pub fn error(text: &str, e: &toml::de::Error) -> anyhow::Error {
    let message = e.to_string();
    match e.span().and_then(|span| key_at(text, &span)) {
        Some(key) => match unknown_choice(e.message()) {
            Some(rule) => anyhow!("{key} {rule}"),
            None => anyhow!("{key}: {}", message.trim_end()),
        },
        None => anyhow!("{}", message.trim_end()),
    }
}

/// serde's "unknown variant `x`, expected `a` or `b`" (or "one of `a`, `b`, `c`") as
/// `= "x": must be "a" or "b"` (`"a", "b" or "c"`); None for another message.
fn unknown_choice(message: &str) -> Option<String> {
    let rest = message.trim_end().strip_prefix("unknown variant `")?;
    let (given, expected) = rest.split_once("`, expected ")?;
    let names: Vec<String> = expected
        .split('`')
        .skip(1)
        .step_by(2)
        .map(|name| format!("\"{name}\""))
        .collect();
    let allowed = match names.split_last()? {
        (last, []) => last.clone(),
        (last, others) => format!("{} or {last}", others.join(", ")),
    };
    Some(format!("= \"{given}\": must be {allowed}"))
}

/// The dotted key (with `[i]` for array entries, counted from 1 as in every message) of the
/// innermost value whose span holds
/// `span`, or None (a syntax error, or a span that is no value's: a key, a header).
pub fn key_at(text: &str, span: &Range<usize>) -> Option<String> {
    let document = ImDocument::parse(text).ok()?;
    let mut path = Vec::new();
    in_table(document.as_table(), span, &mut path).then(|| path.concat())
}

/// Whether `outer` holds `inner`.
fn holds(outer: Option<Range<usize>>, inner: &Range<usize>) -> bool {
    outer.is_some_and(|o| o.start <= inner.start && inner.end <= o.end)
}

/// Searches the entries of `table`, pushing each key tried onto `path`.
fn in_table(table: &Table, span: &Range<usize>, path: &mut Vec<String>) -> bool {
    table.iter().any(|(key, item)| {
        path.push(if path.is_empty() {
            key.to_string()
        } else {
            format!(".{key}")
        });
        let found = in_item(item, span, path);
        if !found {
            path.pop();
        }
        found
    })
}

fn in_item(item: &Item, span: &Range<usize>, path: &mut Vec<String>) -> bool {
    match item {
        Item::None => false,
        Item::Value(value) => in_value(value, span, path),
        // A value written as a table of its own (`[study.site.layers.youngs_modulus]`): a
        // type error starts at its header.
        Item::Table(table) => {
            in_table(table, span, path) || table.span().is_some_and(|t| t.start == span.start)
        }
        Item::ArrayOfTables(tables) => tables.iter().enumerate().any(|(i, table)| {
            path.push(format!("[{}]", i + 1));
            let found = in_table(table, span, path);
            if !found {
                path.pop();
            }
            found
        }),
    }
}

fn in_value(value: &Value, span: &Range<usize>, path: &mut Vec<String>) -> bool {
    let inner = match value {
        Value::Array(array) => array.iter().enumerate().any(|(i, entry)| {
            path.push(format!("[{}]", i + 1));
            let found = in_value(entry, span, path);
            if !found {
                path.pop();
            }
            found
        }),
        Value::InlineTable(table) => table.iter().any(|(key, entry)| {
            path.push(format!(".{key}"));
            let found = in_value(entry, span, path);
            if !found {
                path.pop();
            }
            found
        }),
        _ => false,
    };
    inner || holds(value.span(), span)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key_of(text: &str, value: &str) -> Option<String> {
        let start = text.find(value).unwrap();
        key_at(text, &(start..start + value.len()))
    }

    #[test]
    fn an_unknown_choice_lists_the_names() {
        assert_eq!(
            unknown_choice("unknown variant `foo`, expected `fixed` or `absorbing`").as_deref(),
            Some("= \"foo\": must be \"fixed\" or \"absorbing\"")
        );
        assert_eq!(
            unknown_choice("unknown variant `x`, expected one of `a`, `b`, `c`").as_deref(),
            Some("= \"x\": must be \"a\", \"b\" or \"c\"")
        );
        assert_eq!(unknown_choice("invalid type: integer `3`"), None);
    }

    #[test]
    fn values_in_tables_arrays_and_inline_tables_are_named() {
        let text = "title = \"x\"\n[fem]\nspeed = \"fast\"\nspeeds = [1.0, \"two\"]\n\
                    [[soil.layers]]\nthickness = 2.0\n[[soil.layers]]\nthickness = \"deep\"\n\
                    [track]\nballast = { height = \"tall\" }\n";
        assert_eq!(key_of(text, "\"fast\"").as_deref(), Some("fem.speed"));
        assert_eq!(key_of(text, "\"two\"").as_deref(), Some("fem.speeds[2]"));
        assert_eq!(
            key_of(text, "\"deep\"").as_deref(),
            Some("soil.layers[2].thickness")
        );
        assert_eq!(
            key_of(text, "\"tall\"").as_deref(),
            Some("track.ballast.height")
        );
        assert_eq!(key_of(text, "[fem]").as_deref(), Some("fem"));
        let table = "[[study.site.layers]]\n[study.site.layers.youngs_modulus]\nmean = \"x\"\n";
        let start = table.find("[study.site.layers.youngs_modulus]").unwrap();
        assert_eq!(
            key_at(table, &(start..table.len())).as_deref(),
            Some("study.site.layers[1].youngs_modulus")
        );
    }
}
