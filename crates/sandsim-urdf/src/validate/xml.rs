//! The XML's nesting, bounded before any parser builds a tree of it: the
//! URDF parser (urdf-rs, on RustyXML) recurses once per nested element, so
//! a file of 50 000 nested elements would overflow the stack instead of
//! being refused. The depth is counted from RustyXML's own streaming events,
//! so that no construct reads shallower here than there.

/// Deepest element nesting read (the URDF format itself needs five levels,
/// `robot/link/collision/geometry/mesh`; Gazebo's extensions a few more).
pub const NESTING_MAX: usize = 64;

/// Whether elements nest deeper than [`NESTING_MAX`] before the first
/// syntax error (the parser stops there too; malformed XML is left for it
/// to report): the depth reached, if so.
pub(crate) fn too_deep(text: &str) -> Option<usize> {
    let mut parser = xml::Parser::new();
    parser.feed_str(text);
    let mut depth = 0usize;
    for event in parser {
        match event {
            Ok(xml::Event::ElementStart(_)) => {
                depth += 1;
                if depth > NESTING_MAX {
                    return Some(depth);
                }
            }
            Ok(xml::Event::ElementEnd(_)) => depth = depth.saturating_sub(1),
            Ok(_) => {}
            Err(_) => return None,
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_urdf_is_shallow_and_a_deep_nest_is_found() {
        let urdf = "<?xml version=\"1.0\"?>\n<!-- <a><b><c> -->\n<robot name=\"r\">\n  \
                    <link name=\"a>b\"><visual><geometry><box size=\"1 1 1\"/></geometry>\
                    </visual></link>\n</robot>\n";
        assert_eq!(too_deep(urdf), None);
        let nest = |n: usize| {
            format!(
                "<robot name=\"r\">{}{}</robot>",
                "<x>\n".repeat(n),
                "</x>".repeat(n)
            )
        };
        // <robot> is level 1, the 64th <x> level 65.
        assert_eq!(too_deep(&nest(NESTING_MAX)), Some(NESTING_MAX + 1));
        assert_eq!(too_deep(&nest(NESTING_MAX - 1)), None);
        // Many self-closing siblings are shallow.
        let siblings = format!("<robot name=\"r\">{}</robot>", "<x/>".repeat(1000));
        assert_eq!(too_deep(&siblings), None);
    }

    #[test]
    fn constructs_that_a_hand_written_scan_misread_are_counted_as_the_parser_reads_them() {
        // A processing instruction RustyXML ends at its first `?...>`, and a
        // quote inside a tag name: both hid a deep nest from the scanner
        // this replaced. The check must agree with the tree RustyXML builds.
        let nest = format!("{}{}", "<a>".repeat(100), "</a>".repeat(100));
        for doc in [
            format!("<?x ? ><robot name=\"r\">{nest}</robot>"),
            format!("<robot><a'>{nest}</a'></robot>"),
            format!("<robot><!-- {nest} --></robot>"),
            format!("<robot><![CDATA[{nest}]]></robot>"),
            format!("<robot a=\"/>\">{nest}</robot>"),
        ] {
            assert_eq!(too_deep(&doc).is_some(), too_deep_by_tree(&doc), "{doc}");
        }
    }

    /// Whether RustyXML's tree of `text` is deeper than the limit (for
    /// shallow-enough inputs only: it recurses).
    fn too_deep_by_tree(text: &str) -> bool {
        fn depth(e: &xml::Element) -> usize {
            1 + e
                .children
                .iter()
                .filter_map(|c| match c {
                    xml::Xml::ElementNode(e) => Some(depth(e)),
                    _ => None,
                })
                .max()
                .unwrap_or(0)
        }
        text.parse::<xml::Element>()
            .map(|e| depth(&e) > NESTING_MAX)
            .unwrap_or(false)
    }
}
