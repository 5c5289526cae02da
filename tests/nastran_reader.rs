//! The Nastran bulk-data reader: field formats, continuations, comments, INCLUDE, BEGIN BULK and
//! ENDDATA, field values and typed access, errors, and robustness on corrupted decks.

use std::collections::BTreeMap;
use std::io;
use std::path::{Path, PathBuf};

use flexloads::model::nastran::{
    BulkDeck, Card, Field, NastranError, ReadOptions, read_bulk, read_bulk_str, read_bulk_with,
};
use proptest::prelude::*;

const DC3: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/dc3");

fn read(text: &str) -> BulkDeck {
    match read_bulk_str(text, "deck.bdf", &ReadOptions::default()) {
        Ok(d) => d,
        Err(e) => panic!("unexpected error: {e}"),
    }
}

fn read_err(text: &str) -> String {
    match read_bulk_str(text, "deck.bdf", &ReadOptions::default()) {
        Ok(d) => panic!("expected an error, read {} cards", d.cards.len()),
        Err(e) => e.to_string(),
    }
}

fn only(deck: &BulkDeck) -> &Card {
    assert_eq!(deck.cards.len(), 1, "{:#?}", deck.cards);
    &deck.cards[0]
}

/// A resolver over an in-memory file tree.
fn tree(files: &[(&str, &str)]) -> impl Fn(&Path) -> io::Result<Vec<u8>> {
    let map: BTreeMap<PathBuf, Vec<u8>> = files
        .iter()
        .map(|(p, t)| (PathBuf::from(p), t.as_bytes().to_vec()))
        .collect();
    move |p: &Path| {
        map.get(p)
            .cloned()
            .ok_or_else(|| io::Error::new(io::ErrorKind::NotFound, "no such file"))
    }
}

#[test]
fn small_field_is_read_by_column_with_positions() {
    let deck = read("$ a grid\nGRID    54090001         8.01838-5.97-18 .197264\n");
    let c = only(&deck);
    assert_eq!(c.name, "GRID");
    assert_eq!(c.origin.line, 2);
    assert_eq!(c.origin.file, PathBuf::from("deck.bdf"));
    assert_eq!(c.int(1).unwrap(), 54090001);
    assert_eq!(c.field(2), &Field::Blank);
    assert_eq!(c.real(3).unwrap(), 8.01838);
    assert_eq!(c.real(4).unwrap(), -5.97e-18);
    assert_eq!(c.real(5).unwrap(), 0.197264);
    assert_eq!(c.fields().len(), 6, "trailing blanks are dropped");
    let s = c.span(4).unwrap();
    assert_eq!((s.line, s.column, s.raw.as_str()), (2, 33, "-5.97-18"));
}

#[test]
fn fields_that_fill_their_columns_are_separated_by_position() {
    let c = read("CBAR     5408001 54080015409000154090002  0.0000  0.0000  1.0000\n");
    let c = only(&c);
    let ids: Vec<i64> = (1..=4).map(|i| c.int(i).unwrap()).collect();
    assert_eq!(ids, [5408001, 5408001, 54090001, 54090002]);
    assert_eq!(c.real(7).unwrap(), 1.0);
}

#[test]
fn large_field_with_star_continuation() {
    let text = format!(
        "{:<8}{:>16}{:>16}{:>16}{:>16}{:<8}\n{:<8}{:>16}{:>16}\n",
        "GRID*", "7", "3", "1.2345678901", "-2.5+3", "*G7", "*G7", ".5-3", "5"
    );
    let c = only(&read(&text)).clone();
    assert_eq!(c.name, "GRID");
    assert_eq!(c.int(1).unwrap(), 7);
    assert_eq!(c.int(2).unwrap(), 3);
    assert_eq!(c.real(3).unwrap(), 1.2345678901);
    assert_eq!(c.real(4).unwrap(), -2500.0);
    assert_eq!(c.real(5).unwrap(), 0.5e-3);
    assert_eq!(c.int(6).unwrap(), 5);
    let s = c.span(5).unwrap();
    assert_eq!((s.line, s.column), (2, 9));
}

#[test]
fn free_field_small_and_large() {
    let deck = read(
        "GRID,1,,1.0,2.,-3.5e1\n\
         CBAR,10,20,1,2,0.,0.,1.,,+B1\n\
         +B1,,,1.,2.,3.\n\
         GRID*,2,,1.5,2.5,+\n\
         *,3.5,7\n",
    );
    assert_eq!(deck.cards.len(), 3);
    let g = &deck.cards[0];
    assert_eq!(
        g.fields()[1..],
        [
            Field::Int(1),
            Field::Blank,
            Field::Real(1.0),
            Field::Real(2.0),
            Field::Real(-35.0)
        ]
    );
    assert_eq!(g.span(3).unwrap().column, 9);
    let bar = &deck.cards[1];
    assert_eq!(bar.real(11).unwrap(), 1.0);
    assert_eq!(bar.real(13).unwrap(), 3.0);
    assert_eq!(bar.span(13).unwrap().line, 3);
    let big = &deck.cards[2];
    assert_eq!(big.name, "GRID");
    assert_eq!(big.real(4).unwrap(), 2.5);
    assert_eq!(big.real(5).unwrap(), 3.5);
    assert_eq!(big.int(6).unwrap(), 7);
}

#[test]
fn free_field_line_with_too_many_fields_is_refused() {
    let e = read_err("GRID,1,2,3,4,5,6,7,8,+,9\n");
    assert!(e.starts_with("deck.bdf:1:"), "{e}");
    assert!(e.contains("too many"), "{e}");
}

#[test]
fn explicit_markers_in_field_ten_and_field_one() {
    let text = "\
SET1    6409000164090001THRU    6409003164090101THRU    6409013164090201+
+       THRU    6409023164100001THRU    64100003
CORD2R   5409001       0 8.01838 -5.9-18 .197264 8.01838 1.56-18 -.80273+CS1
+CS1     8.51838 -4.8-16 -.30273
";
    let deck = read(text);
    assert_eq!(deck.cards.len(), 2);
    let set = &deck.cards[0];
    assert_eq!(set.string(9).unwrap(), "THRU");
    assert_eq!(set.int(13).unwrap(), 64100003);
    let cord = &deck.cards[1];
    assert_eq!(cord.real(8).unwrap(), -0.80273);
    assert_eq!(cord.real(9).unwrap(), 8.51838);
    assert_eq!(cord.real(10).unwrap(), -4.8e-16);
}

#[test]
fn marker_in_field_ten_with_blank_field_one() {
    let text = "\
CONM2    541100154100001       0   287.8    0.00    0.00                   +
          73.257    0.00    0.00    0.00    0.00    0.00    0.00
";
    let c = only(&read(text)).clone();
    assert_eq!(c.real(4).unwrap(), 287.8);
    assert_eq!(c.real(9).unwrap(), 73.257);
    assert_eq!(c.real(15).unwrap(), 0.0);
}

#[test]
fn no_markers_at_all_blank_field_one_continues() {
    let text = "\
MONPNT1 WR01
          123456WR090001       0  8.0184  0.0000  0.1973       0

$ comment and a blank line between card and continuation
RBE2      100000  100004  123456  100001  100002  100003  100005  100006
          100007  100008
";
    let deck = read(text);
    assert_eq!(deck.cards.len(), 2);
    let mon = &deck.cards[0];
    assert_eq!(mon.string(1).unwrap(), "WR01");
    assert_eq!(mon.int(9).unwrap(), 123456);
    assert_eq!(mon.string(10).unwrap(), "WR090001");
    assert_eq!(mon.real(14).unwrap(), 0.1973);
    let rbe = &deck.cards[1];
    assert_eq!(rbe.int(10).unwrap(), 100008);
    assert_eq!(rbe.span(10).unwrap().line, 6);
}

#[test]
fn mismatched_continuation_marker_is_refused() {
    let first = "CBAR    1       2       3       4       0.      0.      1.";
    let e = read_err(&format!("{first:<72}+A1\n+B1     1.\n"));
    assert!(e.starts_with("deck.bdf:2: CBAR:"), "{e}");
    assert!(e.contains("'+B1' does not match '+A1'"), "{e}");
}

#[test]
fn continuation_without_a_card_is_refused() {
    let e = read_err("$ header\n+       1       2\n");
    assert!(e.starts_with("deck.bdf:2:"), "{e}");
    assert!(e.contains("no card before it"), "{e}");
}

#[test]
fn comments_columns_past_80_and_tabs() {
    let long = format!(
        "{:<72}{:<8}{}\n",
        "MAT1    1       7.00+10 2.69+10 0.3", "", "IGNORED PAST 80"
    );
    let deck = read(&format!(
        "$ whole-line comment\nGRID    1               1.      2.      3.      $ trailing\n{long}\
         GRID\t2\t\t-1.\t.5\t1.0D+3\n"
    ));
    assert_eq!(deck.cards.len(), 3);
    assert_eq!(deck.cards[0].fields().len(), 6);
    let mat = &deck.cards[1];
    assert_eq!(mat.fields().len(), 5, "{:?}", mat.fields());
    assert_eq!(mat.real(2).unwrap(), 7.0e10);
    let tab = &deck.cards[2];
    assert_eq!(tab.int(1).unwrap(), 2);
    assert_eq!(tab.real(3).unwrap(), -1.0);
    assert_eq!(tab.real(5).unwrap(), 1000.0);
    assert_eq!(tab.span(5).unwrap().column, 41);
}

#[test]
fn nastran_shorthand_reals() {
    let cases = [
        ("7.00+10", 7.0e10),
        (".5-3", 0.5e-3),
        ("1.-4", 1.0e-4),
        ("-2.5+3", -2500.0),
        ("1.0D+3", 1000.0),
        ("1.0d-3", 1.0e-3),
        ("1.E5", 1.0e5),
        ("+.5", 0.5),
        ("-.5", -0.5),
        ("0.00+0", 0.0),
        ("3.553E-2", 0.03553),
        ("1.", 1.0),
        ("-5.97-18", -5.97e-18),
        ("2.9-15", 2.9e-15),
        ("1.5e+2", 150.0),
    ];
    for (text, value) in cases {
        assert_eq!(Field::parse(text), Field::Real(value), "{text}");
    }
    for text in [
        "1E5", "1.2.3", ".", "-", "1.+", "1.0E", "E5", "1.0E+5X", "1. 5", "1.0+999",
    ] {
        assert!(matches!(Field::parse(text), Field::Text(_)), "{text}");
    }
    assert_eq!(Field::parse(" -12 "), Field::Int(-12));
    assert_eq!(Field::parse("+5"), Field::Int(5));
    assert_eq!(Field::parse("        "), Field::Blank);
    assert_eq!(Field::parse("thru"), Field::Text("THRU".into()));
    assert!(matches!(
        Field::parse("99999999999999999999"),
        Field::Text(_)
    ));
}

#[test]
fn typed_accessors_and_their_errors() {
    let deck = read("$\nCONM2   11      22      0       abc     1.5\n        7.\n");
    let c = only(&deck);
    assert_eq!(c.int(1).unwrap(), 11);
    assert_eq!(c.int_or(3, 9).unwrap(), 0);
    assert_eq!(c.int_or_blank(6).unwrap(), None);
    assert_eq!(c.real_or(6, 2.5).unwrap(), 2.5);
    assert_eq!(c.real_or(5, 2.5).unwrap(), 1.5);
    assert_eq!(c.real_or_blank(5).unwrap(), Some(1.5));
    assert_eq!(c.real(9).unwrap(), 7.0);
    assert_eq!(c.string(4).unwrap(), "ABC");
    assert_eq!(c.string_or_blank(7).unwrap(), None);
    assert!(c.blank(8).is_ok());

    let e = c.real(4).unwrap_err().to_string();
    assert_eq!(
        e,
        "deck.bdf:2:33: CONM2 11 (card at line 2), field 4: expected a real number (with a \
         decimal point), found 'abc' (a character string)"
    );
    let e = c.real(3).unwrap_err().to_string();
    assert!(e.contains("field 3: expected a real number"), "{e}");
    assert!(e.contains("found '0' (an integer)"), "{e}");
    let e = c.int(9).unwrap_err().to_string();
    assert!(
        e.starts_with("deck.bdf:3:9: CONM2 11 (card at line 2), field 9"),
        "{e}"
    );
    let e = c.int(30).unwrap_err().to_string();
    assert!(e.starts_with("deck.bdf:3: CONM2 11"), "{e}");
    assert!(e.ends_with("expected an integer, found blank"), "{e}");
    let e = c.string(5).unwrap_err().to_string();
    assert!(
        e.contains("expected a character string, found '1.5' (a real number)"),
        "{e}"
    );
}

#[test]
fn include_nested_relative_quoted_unquoted_and_multiline() {
    let resolver = tree(&[
        (
            "model/sub/a.bdf",
            "GRID    2\ninclude 'deeper/b.bdf'\nGRID    4\n",
        ),
        ("model/sub/deeper/b.bdf", "GRID    3\n"),
        ("model/c.bdf", "GRID    5\n"),
        ("model/long/path/d.bdf", "GRID    6\n"),
    ]);
    let top = "\
GRID    1
INCLUDE 'sub/a.bdf'
Include c.bdf $ unquoted, with a comment
include 'long/
         path/d.bdf'
GRID    7
";
    let deck = read_bulk_with(
        top.as_bytes(),
        "model/top.bdf",
        &ReadOptions::default(),
        &resolver,
    )
    .unwrap();
    let ids: Vec<i64> = deck.cards.iter().map(|c| c.int(1).unwrap()).collect();
    assert_eq!(ids, [1, 2, 3, 4, 5, 6, 7]);
    let b = &deck.cards[2];
    assert_eq!(b.origin.file, PathBuf::from("model/sub/deeper/b.bdf"));
    assert_eq!(b.origin.line, 1);
    assert_eq!(deck.cards[3].origin.line, 3);
    assert_eq!(deck.cards[6].origin.line, 6);
    assert_eq!(deck.files.len(), 5);
}

#[test]
fn include_cycle_is_refused() {
    let resolver = tree(&[
        ("m/a.bdf", "GRID    1\nINCLUDE 'b.bdf'\n"),
        ("m/b.bdf", "GRID    2\n$\nINCLUDE '../m/a.bdf'\n"),
    ]);
    let top = "INCLUDE 'a.bdf'\n";
    let e = read_bulk_with(
        top.as_bytes(),
        "m/top.bdf",
        &ReadOptions::default(),
        &resolver,
    )
    .unwrap_err();
    assert!(matches!(e, NastranError::IncludeCycle { .. }), "{e:?}");
    assert_eq!(
        e.to_string(),
        "m/b.bdf:3: INCLUDE '../m/a.bdf' forms a cycle: m/a.bdf -> m/b.bdf -> m/a.bdf"
    );
    let self_include = "INCLUDE 'top.bdf'\n";
    let e = read_bulk_with(
        self_include.as_bytes(),
        "m/top.bdf",
        &ReadOptions::default(),
        &resolver,
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("cycle: m/top.bdf -> m/top.bdf"),
        "{e}"
    );
}

#[test]
fn missing_include_names_the_including_file_and_line() {
    let resolver = tree(&[("m/a.bdf", "GRID    1\n\ninclude 'nowhere.bdf'\n")]);
    let e = read_bulk_with(
        b"INCLUDE 'a.bdf'\n",
        "m/top.bdf",
        &ReadOptions::default(),
        &resolver,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("m/a.bdf:3: INCLUDE 'nowhere.bdf': cannot read m/nowhere.bdf:"),
        "{e}"
    );
    let e = read_err("GRID    1\nINCLUDE 'x.bdf'\n");
    assert!(e.starts_with("deck.bdf:2: INCLUDE 'x.bdf'"), "{e}");
    assert!(
        e.contains("not available for a deck read from memory"),
        "{e}"
    );
    let e = read_err("GRID    1\nINCLUDE 'x.bdf\nGRID 2\n");
    assert!(
        e.starts_with("deck.bdf:2: INCLUDE: the quoted file name is not closed"),
        "{e}"
    );
}

#[test]
fn include_from_the_file_system() {
    let dir = std::env::temp_dir().join(format!("flexloads-nastran-{}", std::process::id()));
    let sub = dir.join("sub");
    std::fs::create_dir_all(&sub).unwrap();
    std::fs::write(dir.join("top.bdf"), "INCLUDE 'sub/a.bdf'\nGRID    9\n").unwrap();
    std::fs::write(sub.join("a.bdf"), "GRID    8\nINCLUDE '../b.bdf'\n").unwrap();
    std::fs::write(dir.join("b.bdf"), "GRID    7\nINCLUDE 'sub/a.bdf'\n").unwrap();
    let e = read_bulk(dir.join("top.bdf"), &ReadOptions::default()).unwrap_err();
    assert!(matches!(e, NastranError::IncludeCycle { .. }), "{e}");
    std::fs::write(dir.join("b.bdf"), "GRID    7\n").unwrap();
    let deck = read_bulk(dir.join("top.bdf"), &ReadOptions::default()).unwrap();
    let ids: Vec<i64> = deck.cards.iter().map(|c| c.int(1).unwrap()).collect();
    assert_eq!(ids, [8, 7, 9]);
    assert_eq!(deck.cards[1].origin.file, dir.join("b.bdf"));
    let e = read_bulk(dir.join("none.bdf"), &ReadOptions::default()).unwrap_err();
    assert!(matches!(e, NastranError::Read { .. }), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn executive_and_case_control_before_begin_bulk_are_skipped() {
    let text = "\
SOL 103
INCLUDE 'not-read-in-case-control.bdf'
CEND
TITLE = BEGIN BULK is not this line
SUBCASE 1
  METHOD = 1
begin   bulk $ any case
GRID    1
EIGRL   1                       10
enddata
GRID    2 this is after ENDDATA and not read ,,,,,,,,,,,,,,,,,,
";
    let deck = read(text);
    assert_eq!(
        deck.census(),
        BTreeMap::from([("EIGRL".into(), 1), ("GRID".into(), 1)])
    );
    assert_eq!(deck.cards[0].origin.line, 8);
}

#[test]
fn enddata_in_an_included_file_ends_the_deck() {
    let resolver = tree(&[("a.bdf", "GRID    2\nENDDATA\nGRID    3\n")]);
    let deck = read_bulk_with(
        b"GRID    1\nINCLUDE 'a.bdf'\nGRID    4\n",
        "top.bdf",
        &ReadOptions::default(),
        &resolver,
    )
    .unwrap();
    assert_eq!(deck.cards.len(), 2);
}

#[test]
fn a_bulk_only_file_without_begin_bulk_and_a_second_begin_is_refused() {
    assert_eq!(read("GRID    1\nENDDATA\n").cards.len(), 1);
    let e = read_err("BEGIN BULK\nGRID    1\nBEGIN BULK\n");
    assert!(e.starts_with("deck.bdf:3: BEGIN:"), "{e}");
    let e = read_err("SOL 103\nCEND\nGRID    1\n");
    assert!(e.starts_with("deck.bdf:1: -: expected a card name"), "{e}");
    assert!(e.contains("BEGIN BULK"), "{e}");
}

#[test]
fn ignored_cards_are_counted_not_returned() {
    let options = ReadOptions::default().ignore("dmi").ignore("SET1");
    let text = "DMI         W2GJ       0       2\nSET1    1       2\nGRID    1\nDMI     X\n";
    let deck = read_bulk_str(text, "d.bdf", &options).unwrap();
    assert_eq!(deck.cards.len(), 1);
    assert_eq!(
        deck.ignored,
        BTreeMap::from([("DMI".into(), 2), ("SET1".into(), 1)])
    );
}

#[test]
fn unsupported_cards_are_kept() {
    let deck = read("PAERO1  1001\nAEROS   0       0       1.\nGRID    1\n");
    let names: Vec<&str> = deck.cards.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["PAERO1", "AEROS", "GRID"]);
}

#[test]
fn bad_card_names_and_encoding() {
    let e = read_err("GRID    1\n12345678\n");
    assert!(e.starts_with("deck.bdf:2: -: expected a card name in field 1, found '12345678'"));
    let mut bytes = b"$ G\xf6ttingen in Latin-1 is fine in a comment\nGRID    1\n".to_vec();
    let deck = read_bulk_with(&bytes, "l.bdf", &ReadOptions::default(), &tree(&[])).unwrap();
    assert_eq!(deck.cards.len(), 1);
    bytes.extend_from_slice(b"GRID    2       \xff\n");
    let e = read_bulk_with(&bytes, "l.bdf", &ReadOptions::default(), &tree(&[]))
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "l.bdf:3:17: GRID: bytes that are not UTF-8 text (Nastran input is ASCII)"
    );
    let deck = read("GRID    1\r\nGRID    2\r\n");
    assert_eq!(deck.cards[1].int(1).unwrap(), 2);
}

/// Every DC-3 file, read once each (structure_only.bdf with its includes, the others alone),
/// gives the card census of the DC-3 README.
#[test]
fn dc3_card_census() {
    let top = Path::new(DC3).join("fem/structure_only.bdf");
    let structure = read_bulk(&top, &ReadOptions::default()).unwrap();
    assert_eq!(
        structure.files.len(),
        29,
        "the top file and its 28 includes"
    );
    let expected: BTreeMap<String, usize> = [
        ("GRID", 278),
        ("CBAR", 82),
        ("PBAR", 82),
        ("MAT1", 5),
        ("CONM2", 104),
        ("RBE2", 93),
        ("CORD2R", 5),
    ]
    .into_iter()
    .map(|(n, k)| (n.to_string(), k))
    .collect();
    assert_eq!(structure.census(), expected);

    let mut all = structure.census();
    let mut stack = vec![PathBuf::from(DC3)];
    let mut others = 0;
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().to_string();
            if path.is_dir() {
                stack.push(path);
            } else if name != "LICENSE"
                && !name.ends_with(".md")
                && name != "mass_case_M3_payload.bdf"
                && !structure.files.iter().any(|f| f == &path)
            {
                others += 1;
                let deck = read_bulk(&path, &ReadOptions::default()).unwrap();
                for (n, k) in deck.census() {
                    *all.entry(n).or_insert(0) += k;
                }
            }
        }
    }
    assert_eq!(others, 23);
    let readme: BTreeMap<String, usize> = [
        ("GRID", 278),
        ("CBAR", 82),
        ("PBAR", 82),
        ("MAT1", 5),
        ("CONM2", 104),
        ("RBE2", 93),
        ("CORD2R", 12),
        ("CAERO1", 16),
        ("AESURF", 5),
        ("AELIST", 5),
        ("MONPNT1", 32),
        ("AECOMP", 32),
        ("SET1", 37),
        ("DMI", 12),
    ]
    .into_iter()
    .map(|(n, k)| (n.to_string(), k))
    .collect();
    assert_eq!(all, readme);
}

/// Every error's message names a file and a line, and the line exists.
fn check_error(e: &NastranError, files: &[(&str, usize)]) {
    let text = e.to_string();
    let at = e
        .source_line()
        .unwrap_or_else(|| panic!("error without a position: {text}"));
    let prefix = format!("{}:{}", at.file.display(), at.line);
    assert!(text.starts_with(&prefix), "{text}");
    let lines = files
        .iter()
        .find(|(f, _)| Path::new(f) == at.file)
        .unwrap_or_else(|| panic!("unknown file in {text}"))
        .1;
    assert!(at.line >= 1 && at.line <= lines.max(1), "{text}");
}

fn dc3_text(relative: &str) -> Vec<u8> {
    std::fs::read(Path::new(DC3).join(relative)).unwrap()
}

fn line_count(bytes: &[u8]) -> usize {
    bytes.split(|&b| b == b'\n').count()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        let lines = line_count(&bytes);
        match read_bulk_with(&bytes, "r.bdf", &ReadOptions::default(), &tree(&[])) {
            Ok(deck) => for c in &deck.cards {
                for i in 0..c.fields().len() + 2 {
                    if let Err(e) = c.real(i) { check_error(&e, &[("r.bdf", lines)]); }
                    if let Err(e) = c.int(i) { check_error(&e, &[("r.bdf", lines)]); }
                }
            },
            Err(e) => check_error(&e, &[("r.bdf", lines)]),
        }
    }

    #[test]
    fn random_lines_of_bulk_tokens_never_panic(
        lines in proptest::collection::vec(
            proptest::collection::vec(
                prop_oneof![
                    Just("GRID    "), Just("GRID*   "), Just("+       "), Just("*       "),
                    Just("        "), Just(","), Just("\t"), Just("$"), Just("'"),
                    Just("INCLUDE 'x'"), Just("include '"), Just("BEGIN BULK"), Just("ENDDATA"),
                    Just("1.-4"), Just("7.00+10"), Just("12345678"), Just("THRU"), Just("+A"),
                ],
                0..12,
            ),
            0..20,
        )
    ) {
        let text: String = lines.iter().map(|l| l.concat() + "\n").collect();
        let resolver = tree(&[("x", "GRID    1\n+       2\n")]);
        let n = line_count(text.as_bytes());
        if let Err(e) = read_bulk_with(text.as_bytes(), "t.bdf", &ReadOptions::default(), &resolver) {
            check_error(&e, &[("t.bdf", n), ("x", 2)]);
        }
    }

    #[test]
    fn corrupted_dc3_files_never_panic(
        file in prop_oneof![
            Just("fem/export_FUS.csv"),
            Just("fem/export_left-nacell.csv"),
            Just("fem/left-wing/export_left-wing.csv"),
            Just("fem/export_monitoring-stations.csv"),
            Just("fem/left-wing/left-wing.CORD2R_LREFAX"),
        ],
        cut in any::<proptest::sample::Index>(),
        edits in proptest::collection::vec((any::<proptest::sample::Index>(), any::<u8>()), 0..8),
        truncate in any::<bool>(),
    ) {
        let mut bytes = dc3_text(file);
        for (at, byte) in edits {
            let k = at.index(bytes.len());
            bytes[k] = byte;
        }
        if truncate {
            bytes.truncate(cut.index(bytes.len() + 1));
        }
        let lines = line_count(&bytes);
        match read_bulk_with(&bytes, file, &ReadOptions::default(), &tree(&[])) {
            Ok(deck) => for c in &deck.cards {
                for i in 0..c.fields().len() + 1 {
                    if let Err(e) = c.real(i) { check_error(&e, &[(file, lines)]); }
                }
            },
            Err(e) => check_error(&e, &[(file, lines)]),
        }
    }
}
