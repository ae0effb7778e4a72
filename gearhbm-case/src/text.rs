//! Case-file text: UTF-8 with the position of the first invalid byte in the error.

use crate::error::{CaseError, Result};

/// `bytes` as UTF-8, or a syntax error giving the line, column and byte offset of the
/// first invalid byte (TOML files are UTF-8).
pub(crate) fn utf8<'a>(bytes: &'a [u8], origin: &str) -> Result<&'a str> {
    std::str::from_utf8(bytes).map_err(|e| {
        let at = e.valid_up_to();
        let before = &bytes[..at];
        let line = before.iter().filter(|b| **b == b'\n').count() + 1;
        let line_start = before
            .iter()
            .rposition(|b| *b == b'\n')
            .map_or(0, |p| p + 1);
        // columns count characters of the valid prefix of the line
        let column = String::from_utf8_lossy(&before[line_start..]).chars().count() + 1;
        CaseError::Syntax {
            origin: origin.to_string(),
            message: format!(
                "invalid UTF-8 at line {line}, column {column} (byte {at}, 0x{:02x}): a case file is UTF-8 text",
                bytes[at]
            ),
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn position_of_the_first_invalid_byte() {
        let e = utf8(b"[pair]\nab\xffc", "f.toml").unwrap_err().to_string();
        assert!(e.contains("line 2, column 3 (byte 9, 0xff)"), "{e}");
        assert_eq!(utf8("é\n".as_bytes(), "f").unwrap(), "é\n");
    }
}
