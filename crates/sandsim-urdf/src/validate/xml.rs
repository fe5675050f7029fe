//! The XML's nesting, bounded before any parser sees it: the URDF parser
//! recurses once per nested element, so a file of 50 000 nested elements
//! would overflow the stack instead of being refused.

/// Deepest element nesting read (the URDF format itself needs five levels,
/// `robot/link/collision/geometry/mesh`; Gazebo's extensions a few more).
pub const NESTING_MAX: usize = 64;

/// The first place where elements nest deeper than [`NESTING_MAX`]: its
/// line (from 1) and depth. Comments, CDATA sections, processing
/// instructions and declarations open no element; quoted attribute values
/// may hold `>`. Malformed XML is left to the parser.
pub(crate) fn too_deep(text: &str) -> Option<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut depth = 0usize;
    let mut i = 0;
    let line_at = |i: usize| 1 + bytes[..i].iter().filter(|&&b| b == b'\n').count();
    let skip_past = |from: usize, end: &str| {
        text[from..]
            .find(end)
            .map_or(bytes.len(), |k| from + k + end.len())
    };
    while i < bytes.len() {
        if bytes[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &text[i..];
        if rest.starts_with("<!--") {
            i = skip_past(i + 4, "-->");
        } else if rest.starts_with("<![CDATA[") {
            i = skip_past(i + 9, "]]>");
        } else if rest.starts_with("<?") {
            i = skip_past(i + 2, "?>");
        } else if rest.starts_with("<!") {
            i = skip_past(i + 2, ">");
        } else if rest.starts_with("</") {
            depth = depth.saturating_sub(1);
            i = skip_past(i + 2, ">");
        } else {
            // A start tag: to its closing `>`, outside quoted values.
            let start = i;
            let mut quote = None;
            i += 1;
            while i < bytes.len() {
                match (quote, bytes[i]) {
                    (None, b'"' | b'\'') => quote = Some(bytes[i]),
                    (Some(q), b) if b == q => quote = None,
                    (None, b'>') => break,
                    _ => {}
                }
                i += 1;
            }
            let empty = i > start && bytes[i - 1] == b'/';
            if !empty {
                depth += 1;
                if depth > NESTING_MAX {
                    return Some((line_at(start), depth));
                }
            }
            i += 1;
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_urdf_is_shallow_and_a_deep_nest_is_found_at_its_line() {
        let urdf = "<?xml version=\"1.0\"?>\n<!-- <a><b><c> -->\n<robot name=\"r\">\n  \
                    <link name=\"a>b\"><visual><geometry><box size=\"1 1 1\"/></geometry>\
                    </visual></link>\n</robot>\n";
        assert_eq!(too_deep(urdf), None);
        let deep = format!(
            "<robot name=\"r\">\n{}{}</robot>",
            "<x>\n".repeat(NESTING_MAX),
            "</x>".repeat(NESTING_MAX)
        );
        // <robot> is level 1, the 64th <x> level 65, on line 65.
        assert_eq!(too_deep(&deep), Some((NESTING_MAX + 1, NESTING_MAX + 1)));
        let just = format!(
            "<robot name=\"r\">{}{}</robot>",
            "<x>".repeat(NESTING_MAX - 1),
            "</x>".repeat(NESTING_MAX - 1)
        );
        assert_eq!(too_deep(&just), None);
    }
}
