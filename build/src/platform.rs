//! From a Rust target triple to the FMU's platform folder, library file name
//! and the flags that make a shipped binary lean.
//!
//! Folders follow FMI 2.0.4 §2.3: the classic names (`win64`, `linux64`,
//! `darwin64`, and the 32-bit ones) where FMI 2.0 defines them, else the
//! FMI 3.0 platform tuple `<arch>-<os>` that 2.0.4 admits (`aarch64-linux`).
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Os {
    Linux,
    Windows,
    Darwin,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Platform {
    /// The Rust target triple, e.g. `x86_64-pc-windows-gnu`.
    pub triple: String,
    /// The folder under `binaries/` of an FMI 2.0 package, e.g. `win64`.
    pub folder: &'static str,
    /// The folder of an FMI 3.0 package: its platform tuple (FMI 3.0
    /// §2.5.1.1), e.g. `x86_64-windows`.
    pub fmi3_tuple: &'static str,
    pub os: Os,
}

/// The triples a full build ships, in the order they are built.
pub const SHIPPED: [&str; 3] = [
    "x86_64-unknown-linux-gnu",
    "x86_64-pc-windows-gnu",
    "aarch64-unknown-linux-gnu",
];

/// The glibc whose symbol versions the linux64 binaries are linked against
/// (scripts/zig-cc.sh): 2.17 is the oldest Rust's std supports.
pub const GLIBC_BASELINE: &str = "2.17";

impl Platform {
    pub fn from_triple(triple: &str) -> Result<Platform, String> {
        let arch = triple.split('-').next().unwrap_or("");
        let os = if triple.contains("-windows") {
            Os::Windows
        } else if triple.contains("-linux") {
            Os::Linux
        } else if triple.contains("-apple-darwin") {
            Os::Darwin
        } else {
            return Err(format!(
                "'{triple}' is not a Linux, Windows or macOS target triple"
            ));
        };
        let (folder, fmi3_tuple) = match (arch, os) {
            ("x86_64", Os::Windows) => ("win64", "x86_64-windows"),
            ("i686" | "i586", Os::Windows) => ("win32", "x86-windows"),
            ("x86_64", Os::Linux) => ("linux64", "x86_64-linux"),
            ("i686" | "i586", Os::Linux) => ("linux32", "x86-linux"),
            ("x86_64", Os::Darwin) => ("darwin64", "x86_64-darwin"),
            ("aarch64", Os::Linux) => ("aarch64-linux", "aarch64-linux"),
            ("aarch64", Os::Darwin) => ("aarch64-darwin", "aarch64-darwin"),
            _ => {
                return Err(format!(
                    "no FMI platform folder is defined for '{triple}' (architecture '{arch}')"
                ))
            }
        };
        Ok(Platform {
            triple: triple.to_owned(),
            folder,
            fmi3_tuple,
            os,
        })
    }

    /// `--target`'s value parser.
    pub fn from_triple_arg(s: &str) -> Result<Platform, String> {
        Self::from_triple(s.trim())
    }

    pub fn shipped() -> Vec<Platform> {
        SHIPPED
            .iter()
            .map(|t| Self::from_triple(t).expect("a known triple"))
            .collect()
    }

    pub fn extension(&self) -> &'static str {
        match self.os {
            Os::Windows => "dll",
            Os::Linux => "so",
            Os::Darwin => "dylib",
        }
    }

    /// The file cargo writes for a `cdylib` named `lib_name`.
    pub fn library_file(&self, lib_name: &str) -> String {
        match self.os {
            Os::Windows => format!("{lib_name}.dll"),
            _ => format!("lib{lib_name}.{}", self.extension()),
        }
    }

    /// Flags of a shipped build, as cargo `--config` values: no debug info
    /// and no symbol table (the dynamic exports stay), and the workspace and
    /// cargo's registry written as `.` and `cargo` in whatever paths remain
    /// (panic locations), so no build-machine path ships. On Windows the C
    /// runtime and winpthreads are linked in (`crt-static`), so the DLL
    /// imports only system DLLs.
    pub fn config(&self, root: &Path) -> Vec<String> {
        let mut flags = vec![
            "-C".to_owned(),
            "debuginfo=0".to_owned(),
            "-C".to_owned(),
            "strip=symbols".to_owned(),
            format!("--remap-path-prefix={}=.", root.display()),
            format!("--remap-path-prefix={}=cargo", cargo_home().display()),
        ];
        if self.os == Os::Windows {
            flags.extend(["-C".to_owned(), "target-feature=+crt-static".to_owned()]);
        }
        let list: Vec<String> = flags.iter().map(|f| toml_string(f)).collect();
        let mut config = vec![format!(
            "target.{}.rustflags=[{}]",
            self.triple,
            list.join(",")
        )];
        if self.zig_target().is_some() {
            let zig = root.join("scripts").join("zig-cc.sh");
            config.push(format!(
                "target.{}.linker={}",
                self.triple,
                toml_string(&zig.to_string_lossy())
            ));
        }
        config
    }

    /// The target `zig cc` links a Linux binary for (with the glibc version
    /// appended by scripts/zig-cc.sh), so that it runs on every glibc since
    /// [`GLIBC_BASELINE`] and not only on the build machine's (Debian 12's
    /// glibc 2.36 made the binaries need 2.34). `None`: the linker of
    /// `.cargo/config.toml`.
    pub fn zig_target(&self) -> Option<&'static str> {
        match (self.os, self.triple.split('-').next()) {
            (Os::Linux, Some("x86_64")) if self.triple.ends_with("-linux-gnu") => {
                Some("x86_64-linux-gnu")
            }
            (Os::Linux, Some("aarch64")) if self.triple.ends_with("-linux-gnu") => {
                Some("aarch64-linux-gnu")
            }
            _ => None,
        }
    }
}

fn cargo_home() -> PathBuf {
    std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cargo")))
        .unwrap_or_else(|| PathBuf::from("/nonexistent-cargo-home"))
}

/// A TOML basic string, for cargo's `--config KEY=VALUE`.
fn toml_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folders_follow_fmi_2_0_4() {
        for (triple, folder, tuple, file) in [
            ("x86_64-unknown-linux-gnu", "linux64", "x86_64-linux", "libm.so"),
            ("x86_64-pc-windows-gnu", "win64", "x86_64-windows", "m.dll"),
            ("x86_64-pc-windows-msvc", "win64", "x86_64-windows", "m.dll"),
            ("i686-pc-windows-gnu", "win32", "x86-windows", "m.dll"),
            ("aarch64-unknown-linux-gnu", "aarch64-linux", "aarch64-linux", "libm.so"),
            ("x86_64-apple-darwin", "darwin64", "x86_64-darwin", "libm.dylib"),
            ("aarch64-apple-darwin", "aarch64-darwin", "aarch64-darwin", "libm.dylib"),
        ] {
            let p = Platform::from_triple(triple).unwrap();
            assert_eq!(
                (p.folder, p.fmi3_tuple, p.library_file("m").as_str()),
                (folder, tuple, file),
                "{triple}"
            );
        }
    }

    #[test]
    fn unknown_triples_are_refused_by_name() {
        for t in [
            "riscv64gc-unknown-linux-gnu",
            "wasm32-unknown-unknown",
            "linux64",
        ] {
            let e = Platform::from_triple(t).unwrap_err();
            assert!(e.contains(&format!("'{t}'")), "{e}");
        }
    }

    #[test]
    fn config_values_are_toml() {
        assert_eq!(toml_string(r#"a "b" \c"#), r#""a \"b\" \\c""#);
        let c = Platform::from_triple("x86_64-pc-windows-gnu")
            .unwrap()
            .config(Path::new("/w s/root"));
        assert_eq!(
            c.len(),
            1,
            "windows links with the .cargo/config.toml linker"
        );
        assert!(
            c[0].starts_with("target.x86_64-pc-windows-gnu.rustflags=[\"-C\",\"debuginfo=0\""),
            "{}",
            c[0]
        );
        assert!(
            c[0].contains("\"--remap-path-prefix=/w s/root=.\""),
            "{}",
            c[0]
        );
        assert!(c[0].contains("\"target-feature=+crt-static\""), "{}", c[0]);
        let l = Platform::from_triple(SHIPPED[0])
            .unwrap()
            .config(Path::new("/r"));
        assert_eq!(
            l[1],
            "target.x86_64-unknown-linux-gnu.linker=\"/r/scripts/zig-cc.sh\""
        );
        let a = Platform::from_triple(SHIPPED[2]).unwrap();
        assert_eq!(
            a.config(Path::new("/r"))[1],
            "target.aarch64-unknown-linux-gnu.linker=\"/r/scripts/zig-cc.sh\""
        );
        assert_eq!(a.zig_target(), Some("aarch64-linux-gnu"));
        assert_eq!(
            Platform::from_triple("x86_64-unknown-linux-musl")
                .unwrap()
                .zig_target(),
            None
        );
    }
}
