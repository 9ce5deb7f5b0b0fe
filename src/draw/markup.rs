//! Label markup: plain text with `$…$` math spans, parsed into a small tree.
//!
//! The grammar is a tiny, forgiving subset of TeX:
//!
//! * Outside `$…$` everything is plain text (set in DejaVu Sans). `\$` is a literal
//!   dollar; an unmatched `$` is literal too.
//! * Inside math, Latin and Greek letters are variables (italic); digits, operators,
//!   punctuation, spaces and other scripts are upright; the names `cos sin tan max min
//!   exp log ln proj Proj` are upright words. `-` becomes a real minus sign `−`.
//! * `_x` / `_{…}` make a subscript, `^x` / `^{…}` a superscript of the atom before
//!   (a letter, a digit, a function name or a `{…}` group); both on one base stack.
//!   Groups nest (`e^{x_1}`); nesting deeper than [`MAX_DEPTH`] is kept as literal text.
//! * `\{ \} \_ \^ \\ \$` are literal characters, `\,` a thin space; `\alpha` … `\Omega`,
//!   `\cdot \times \pm \le \ge \ne \approx \infty \to \ll \gg` name their symbols;
//!   `\text{…}` and `\mathrm{…}` set letters upright (`f_{\text{att}}`). An unknown
//!   command is printed as written.
//!
//! Bad markup never fails: an unclosed `{` runs to the end of the span, a stray `}` and a
//! trailing `_` or `^` are printed as they are.

/// Nesting depth of `{…}` groups beyond which braces are taken literally.
pub const MAX_DEPTH: usize = 8;

/// Function names set upright inside math.
const FUNCTIONS: [&str; 10] = ["cos", "sin", "tan", "max", "min", "exp", "log", "ln", "proj", "Proj"];

/// How a run of characters is set; the text style's weight then picks the face.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// Plain label text (DejaVu Sans).
    Text,
    /// A math variable (DejaVu Serif Italic).
    MathItalic,
    /// Upright math: digits, operators, function names (DejaVu Serif).
    MathUpright,
}

/// A node of parsed markup.
#[derive(Clone, Debug, PartialEq)]
pub enum Node {
    /// Characters set in one role.
    Run {
        /// The characters.
        text: String,
        /// How they are set.
        role: Role,
    },
    /// A base with an optional subscript and superscript (empty lists when absent).
    Scripts {
        /// The nucleus.
        base: Vec<Node>,
        /// The subscript, set smaller and lower.
        sub: Vec<Node>,
        /// The superscript, set smaller and higher.
        sup: Vec<Node>,
    },
}

impl Node {
    /// A run node (for tests and hand-built trees).
    #[must_use]
    pub fn run(text: &str, role: Role) -> Node {
        Node::Run { text: text.to_string(), role }
    }
}

/// The characters a label shows, as plain text: scripts follow their base after `_` and
/// `^` (`$k_a I_a$` → `k_a I_a`, `$cos^α θ$` → `cos^α θ`).
#[must_use]
pub fn plain_text(markup: &str) -> String {
    fn push(nodes: &[Node], out: &mut String) {
        for n in nodes {
            match n {
                Node::Run { text, .. } => out.push_str(text),
                Node::Scripts { base, sub, sup } => {
                    push(base, out);
                    for (mark, script) in [('_', sub), ('^', sup)] {
                        if !script.is_empty() {
                            out.push(mark);
                            push(script, out);
                        }
                    }
                }
            }
        }
    }
    let mut out = String::new();
    push(&parse(markup), &mut out);
    out
}

/// Parses label markup into nodes; adjacent runs of one role are merged.
///
/// Never fails; see the module docs for how bad markup is treated.
#[must_use]
pub fn parse(markup: &str) -> Vec<Node> {
    let chars: Vec<char> = markup.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        match chars[i] {
            '\\' if chars.get(i + 1) == Some(&'$') => {
                push_char(&mut out, '$', Role::Text);
                i += 2;
            }
            '$' => match closing_dollar(&chars, i + 1) {
                Some(end) => {
                    let mut pos = 0;
                    let math = &chars[i + 1..end];
                    let atoms = parse_math(math, &mut pos, 0, false);
                    out.extend(flatten(atoms));
                    i = end + 1;
                }
                None => {
                    push_char(&mut out, '$', Role::Text);
                    i += 1;
                }
            },
            c => {
                push_char(&mut out, c, Role::Text);
                i += 1;
            }
        }
    }
    merge(out)
}

/// Index of the `$` closing a span that starts at `from`, skipping `\$`.
fn closing_dollar(chars: &[char], from: usize) -> Option<usize> {
    let mut i = from;
    while i < chars.len() {
        match chars[i] {
            '\\' => i += 2,
            '$' => return Some(i),
            _ => i += 1,
        }
    }
    None
}

/// An element of a math list before scripts are attached.
enum Atom {
    Node(Node),
    Group(Vec<Node>),
}

impl Atom {
    fn into_nodes(self) -> Vec<Node> {
        match self {
            Atom::Node(n) => vec![n],
            Atom::Group(g) => g,
        }
    }
}

fn flatten(atoms: Vec<Atom>) -> Vec<Node> {
    merge(atoms.into_iter().flat_map(Atom::into_nodes).collect())
}

fn upright(c: char) -> Atom {
    Atom::Node(Node::Run { text: c.to_string(), role: Role::MathUpright })
}

/// Parses a math list from `pos` until the end or, inside a group, the closing `}`.
fn parse_math(chars: &[char], pos: &mut usize, depth: usize, in_group: bool) -> Vec<Atom> {
    let mut atoms: Vec<Atom> = Vec::new();
    while *pos < chars.len() {
        let c = chars[*pos];
        *pos += 1;
        match c {
            '}' if in_group => return atoms,
            '{' if depth < MAX_DEPTH => {
                let inner = parse_math(chars, pos, depth + 1, true);
                atoms.push(Atom::Group(flatten(inner)));
            }
            '_' | '^' => match parse_argument(chars, pos, depth) {
                Some(arg) => attach(&mut atoms, c == '^', arg),
                None => atoms.push(upright(c)),
            },
            '\\' => atoms.push(Atom::Group(command(chars, pos))),
            c if c.is_ascii_alphabetic() => {
                let start = *pos - 1;
                while *pos < chars.len() && chars[*pos].is_ascii_alphabetic() {
                    *pos += 1;
                }
                let word: String = chars[start..*pos].iter().collect();
                if FUNCTIONS.contains(&word.as_str()) {
                    atoms.push(Atom::Node(Node::Run { text: word, role: Role::MathUpright }));
                } else {
                    for l in word.chars() {
                        atoms.push(Atom::Node(Node::run(&l.to_string(), Role::MathItalic)));
                    }
                }
            }
            c => atoms.push(Atom::Node(math_char(c))),
        }
    }
    atoms
}

/// The argument of `_` or `^`: a `{…}` group or one character; `None` at the end.
fn parse_argument(chars: &[char], pos: &mut usize, depth: usize) -> Option<Vec<Node>> {
    let c = *chars.get(*pos)?;
    *pos += 1;
    match c {
        '{' if depth < MAX_DEPTH => Some(flatten(parse_math(chars, pos, depth + 1, true))),
        '\\' => Some(command(chars, pos)),
        c if c.is_ascii_alphabetic() => Some(vec![Node::run(&c.to_string(), Role::MathItalic)]),
        c => Some(vec![math_char(c)]),
    }
}

/// What follows a backslash (already consumed) in math: an escaped character, a Greek
/// letter or symbol name, or `\text{…}` / `\mathrm{…}` (upright letters); anything
/// else is kept literally.
fn command(chars: &[char], pos: &mut usize) -> Vec<Node> {
    let Some(&next) = chars.get(*pos) else { return vec![Node::run("\\", Role::MathUpright)] };
    if !next.is_ascii_alphabetic() {
        *pos += 1;
        return vec![match next {
            ',' => Node::run("\u{2009}", Role::MathUpright),
            c @ ('$' | '{' | '}' | '_' | '^' | '\\' | ' ') => Node::run(&c.to_string(), Role::MathUpright),
            c => Node::run(&format!("\\{c}"), Role::MathUpright),
        }];
    }
    let start = *pos;
    while *pos < chars.len() && chars[*pos].is_ascii_alphabetic() {
        *pos += 1;
    }
    let name: String = chars[start..*pos].iter().collect();
    if matches!(name.as_str(), "text" | "mathrm") && chars.get(*pos) == Some(&'{') {
        let close = chars[*pos..].iter().position(|&c| c == '}').map_or(chars.len(), |i| *pos + i);
        let text: String = chars[*pos + 1..close].iter().collect();
        *pos = (close + 1).min(chars.len());
        return vec![Node::Run { text, role: Role::MathUpright }];
    }
    match symbol(&name) {
        Some(c) => vec![math_char(c)],
        None => vec![Node::run(&format!("\\{name}"), Role::MathUpright)],
    }
}

/// The character a TeX command name stands for.
fn symbol(name: &str) -> Option<char> {
    const GREEK: [(&str, char); 35] = [
        ("alpha", 'α'),
        ("beta", 'β'),
        ("gamma", 'γ'),
        ("delta", 'δ'),
        ("epsilon", 'ε'),
        ("varepsilon", 'ε'),
        ("zeta", 'ζ'),
        ("eta", 'η'),
        ("theta", 'θ'),
        ("vartheta", 'ϑ'),
        ("iota", 'ι'),
        ("kappa", 'κ'),
        ("lambda", 'λ'),
        ("mu", 'μ'),
        ("nu", 'ν'),
        ("xi", 'ξ'),
        ("pi", 'π'),
        ("rho", 'ρ'),
        ("sigma", 'σ'),
        ("tau", 'τ'),
        ("upsilon", 'υ'),
        ("phi", 'φ'),
        ("varphi", 'φ'),
        ("chi", 'χ'),
        ("psi", 'ψ'),
        ("omega", 'ω'),
        ("Gamma", 'Γ'),
        ("Delta", 'Δ'),
        ("Theta", 'Θ'),
        ("Lambda", 'Λ'),
        ("Pi", 'Π'),
        ("Sigma", 'Σ'),
        ("Phi", 'Φ'),
        ("Psi", 'Ψ'),
        ("Omega", 'Ω'),
    ];
    const SYMBOLS: [(&str, char); 16] = [
        ("cdot", '·'),
        ("times", '×'),
        ("pm", '±'),
        ("le", '≤'),
        ("leq", '≤'),
        ("ge", '≥'),
        ("geq", '≥'),
        ("ne", '≠'),
        ("neq", '≠'),
        ("approx", '≈'),
        ("infty", '∞'),
        ("to", '→'),
        ("ll", '≪'),
        ("gg", '≫'),
        ("circ", '°'),
        ("sum", 'Σ'),
    ];
    GREEK.iter().chain(SYMBOLS.iter()).find(|(n, _)| *n == name).map(|(_, c)| *c)
}

/// A single non-ASCII-letter math character as a node.
fn math_char(c: char) -> Node {
    let is_greek = matches!(c, '\u{0370}'..='\u{03FF}' | '\u{1F00}'..='\u{1FFF}') && c.is_alphabetic();
    match c {
        '-' => Node::run("\u{2212}", Role::MathUpright),
        c if is_greek => Node::run(&c.to_string(), Role::MathItalic),
        c => Node::run(&c.to_string(), Role::MathUpright),
    }
}

/// Attaches a sub- or superscript to the last atom (an empty base when there is none).
fn attach(atoms: &mut Vec<Atom>, is_sup: bool, arg: Vec<Node>) {
    // A base that already has the other script takes this one too (`x_1^2`).
    if let Some(Atom::Node(Node::Scripts { sub, sup, .. })) = atoms.last_mut() {
        let slot = if is_sup { sup } else { sub };
        if slot.is_empty() {
            *slot = arg;
            return;
        }
    }
    let base = atoms.pop().map(Atom::into_nodes).unwrap_or_default();
    let (sub, sup) = if is_sup { (Vec::new(), arg) } else { (arg, Vec::new()) };
    atoms.push(Atom::Node(Node::Scripts { base, sub, sup }));
}

fn push_char(out: &mut Vec<Node>, c: char, role: Role) {
    out.push(Node::Run { text: c.to_string(), role });
}

/// Merges adjacent runs of the same role.
fn merge(nodes: Vec<Node>) -> Vec<Node> {
    let mut out: Vec<Node> = Vec::with_capacity(nodes.len());
    for n in nodes {
        match (out.last_mut(), &n) {
            (Some(Node::Run { text, role }), Node::Run { text: t, role: r }) if role == r => text.push_str(t),
            _ => out.push(n),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::Role::{MathItalic as It, MathUpright as Up, Text};
    use super::*;

    #[test]
    fn plain_text_keeps_what_is_shown() {
        assert_eq!(plain_text("$k_a I_a$"), "k_a I_a");
        assert_eq!(plain_text("$cos^α θ$ and $f_{\\text{att}}$"), "cos^α θ and f_att");
        assert_eq!(plain_text("Фонг, 5 \\$"), "Фонг, 5 $");
    }

    fn run(t: &str, r: Role) -> Node {
        Node::run(t, r)
    }

    fn scripts(base: Vec<Node>, sub: Vec<Node>, sup: Vec<Node>) -> Node {
        Node::Scripts { base, sub, sup }
    }

    #[test]
    fn plain_text_is_one_run() {
        assert_eq!(parse("Фонг αβθ Blinn"), vec![run("Фонг αβθ Blinn", Text)]);
        assert_eq!(parse(""), vec![]);
    }

    #[test]
    fn subscript_on_italic_variable() {
        assert_eq!(parse("$k_d$"), vec![scripts(vec![run("k", It)], vec![run("d", It)], vec![])]);
    }

    #[test]
    fn function_name_with_superscript() {
        assert_eq!(
            parse("$cos^α θ$"),
            vec![scripts(vec![run("cos", Up)], vec![], vec![run("α", It)]), run(" ", Up), run("θ", It),]
        );
    }

    #[test]
    fn polynomial_attenuation() {
        let sub = |d: &str| scripts(vec![run("a", It)], vec![run(d, Up)], vec![]);
        assert_eq!(
            parse("$a_0 + a_1 d + a_2 d^2$"),
            vec![
                sub("0"),
                run(" + ", Up),
                sub("1"),
                run(" ", Up),
                run("d", It),
                run(" + ", Up),
                sub("2"),
                run(" ", Up),
                scripts(vec![run("d", It)], vec![], vec![run("2", Up)]),
            ]
        );
    }

    #[test]
    fn dot_product_and_text_around_math() {
        assert_eq!(
            parse("max(0, $N·L$)"),
            vec![run("max(0, ", Text), run("N", It), run("·", Up), run("L", It), run(")", Text)]
        );
    }

    #[test]
    fn groups_nest_and_scripts_stack() {
        assert_eq!(
            parse("$e^{x_1}$"),
            vec![scripts(
                vec![run("e", It)],
                vec![],
                vec![scripts(vec![run("x", It)], vec![run("1", Up)], vec![])]
            )]
        );
        assert_eq!(
            parse("$x_1^2$"),
            vec![scripts(vec![run("x", It)], vec![run("1", Up)], vec![run("2", Up)])]
        );
        assert_eq!(
            parse("$a_{2}d^{2}$"),
            vec![
                scripts(vec![run("a", It)], vec![run("2", Up)], vec![]),
                scripts(vec![run("d", It)], vec![], vec![run("2", Up)]),
            ]
        );
    }

    #[test]
    fn minus_and_escapes() {
        assert_eq!(parse("$-x$"), vec![run("\u{2212}", Up), run("x", It)]);
        assert_eq!(parse(r"cost \$5"), vec![run("cost $5", Text)]);
        assert_eq!(parse(r"$\{a\}$"), vec![run("{", Up), run("a", It), run("}", Up)]);
    }

    #[test]
    fn commands() {
        assert_eq!(
            parse(r"$f_{\text{att}} \cdot \alpha$"),
            vec![scripts(vec![run("f", It)], vec![run("att", Up)], vec![]), run(" · ", Up), run("α", It),]
        );
        assert_eq!(parse(r"$cos^\alpha$"), vec![scripts(vec![run("cos", Up)], vec![], vec![run("α", It)])]);
        assert_eq!(parse(r"$\foo x$"), vec![run("\\foo ", Up), run("x", It)]);
        assert_eq!(parse(r"$\text{ab$"), vec![run("ab", Up)]);
        assert_eq!(parse(r"$x\$"), vec![run("$x$", Text)], "an escaped dollar does not close math");
    }

    #[test]
    fn bad_markup_is_kept_not_lost() {
        assert_eq!(parse("$x_$"), vec![run("x", It), run("_", Up)]);
        assert_eq!(parse("a $b"), vec![run("a $b", Text)]);
        assert_eq!(parse("$}x$"), vec![run("}", Up), run("x", It)]);
        assert_eq!(parse("$x^{2$"), vec![scripts(vec![run("x", It)], vec![], vec![run("2", Up)])]);
        let deep = format!("${}x{}$", "{".repeat(50), "}".repeat(50));
        assert!(!parse(&deep).is_empty());
        for s in ["$", "$$", "\\", "$\\$", "^", "$^$", "$_{$", "}{", "$x_1_2^3^4$"] {
            let _ = parse(s);
        }
    }
}
