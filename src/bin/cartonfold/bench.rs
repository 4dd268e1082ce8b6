//! `cartonfold bench`: side-by-side measurements in one run.

pub fn run(_quick: bool) -> Result<String, String> {
    Ok(String::new())
}
