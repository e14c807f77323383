//! A check of MJCF text before MuJoCo reads it: numeric attributes must be
//! finite, and the timestep positive and small enough to integrate.
//!
//! MuJoCo 2.2.2 accepts `mass="nan"` or `size="inf"` and compiles them into
//! a model whose first step already fails or silently uses another value;
//! `timestep="5"` compiles and diverges. Checked here, such a file is one
//! error naming the line, the element, the attribute and the value.

/// Attributes whose values are names or paths, never numbers.
const TEXT_ATTRIBUTES: [&str; 12] = [
    "name",
    "class",
    "childclass",
    "file",
    "meshdir",
    "texturedir",
    "model",
    "material",
    "texture",
    "mesh",
    "hfield",
    "target",
];

/// Largest timestep (s) accepted: 0.05 s integrates nothing this crate
/// simulates stably (MuJoCo's default is 0.002 s).
pub const MAX_TIMESTEP: f64 = 0.05;

/// The first bad number in `text`: `line L: <element attr="value">: why`.
pub fn first_bad_number(text: &str) -> Option<String> {
    for (ln, line) in text.lines().enumerate() {
        let mut rest = line;
        let mut element = "";
        while let Some(eq) = rest.find("=\"") {
            let before = &rest[..eq];
            if let Some(lt) = before.rfind('<') {
                element = before[lt + 1..].split_whitespace().next().unwrap_or("");
            }
            let attr = before
                .rsplit(|c: char| c.is_whitespace() || c == '<')
                .next()
                .unwrap_or("");
            let after = &rest[eq + 2..];
            let Some(end) = after.find('"') else { break };
            let value = &after[..end];
            rest = &after[end + 1..];
            if TEXT_ATTRIBUTES.contains(&attr) {
                continue;
            }
            let numbers: Option<Vec<f64>> =
                value.split_whitespace().map(|t| t.parse().ok()).collect();
            let Some(numbers) = numbers.filter(|n| !n.is_empty()) else {
                continue;
            };
            let at = format!("line {}: <{element} {attr}=\"{value}\">", ln + 1);
            if numbers.iter().any(|v| !v.is_finite()) {
                return Some(format!("{at}: not a finite number"));
            }
            if attr == "timestep" && !(numbers[0] > 0.0 && numbers[0] <= MAX_TIMESTEP) {
                return Some(format!(
                    "{at}: the timestep must be in (0, {MAX_TIMESTEP}] s"
                ));
            }
            if attr == "mass" && numbers[0] < 0.0 {
                return Some(format!("{at}: a mass cannot be negative (kg)"));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_numbers_are_found_with_their_line_and_attribute() {
        let ok = "<mujoco>\n<option timestep=\"0.002\"/>\n<geom name=\"inf\" size=\"0.1 0.2\" mass=\"1\"/>\n</mujoco>";
        assert_eq!(first_bad_number(ok), None);
        let nan =
            "<mujoco>\n  <geom type=\"box\" size=\"0.05 0.05 0.05\" mass=\"nan\"/>\n</mujoco>";
        let e = first_bad_number(nan).unwrap();
        assert!(e.starts_with("line 2: <geom mass=\"nan\">"), "{e}");
        let dt = "<mujoco><option timestep=\"5\"/></mujoco>";
        assert!(first_bad_number(dt)
            .unwrap()
            .contains("timestep must be in"));
        let inf = "<mujoco><body pos=\"0 0 inf\"/></mujoco>";
        assert!(first_bad_number(inf)
            .unwrap()
            .contains("<body pos=\"0 0 inf\">"));
        assert!(first_bad_number("<geom mass=\"-1\"/>")
            .unwrap()
            .contains("negative"));
    }
}
