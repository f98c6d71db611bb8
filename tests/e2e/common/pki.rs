//! Test certificates for the bridge's TLS link, made in the test (rcgen; no key is committed):
//! a CA, the remote bridge's certificate for 127.0.0.1 and a stand-in's, written as PEM files
//! with the keys at mode 0600.

use rcgen::{
    BasicConstraints, CertificateParams, DnType, ExtendedKeyUsagePurpose, IsCa, Issuer, KeyPair,
    KeyUsagePurpose,
};
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};

/// A CA that signs certificates.
pub struct Ca {
    /// Its certificate's PEM file.
    pub pem: PathBuf,
    issuer: Issuer<'static, KeyPair>,
    dir: PathBuf,
}

/// One end's files: the CA it trusts, its certificate, its key.
#[derive(Debug, Clone)]
pub struct EndFiles {
    /// The CA certificate this end trusts.
    pub ca: PathBuf,
    /// This end's certificate.
    pub cert: PathBuf,
    /// This end's private key.
    pub key: PathBuf,
}

impl EndFiles {
    /// `--tls-ca CA --tls-cert CERT --tls-key KEY`.
    pub fn flags(&self) -> Vec<String> {
        let s = |p: &Path| p.to_str().expect("utf-8 path").to_owned();
        vec![
            "--tls-ca".into(),
            s(&self.ca),
            "--tls-cert".into(),
            s(&self.cert),
            "--tls-key".into(),
            s(&self.key),
        ]
    }

    /// The same end trusting another CA.
    pub fn trusting(&self, ca: &Ca) -> Self {
        Self {
            ca: ca.pem.clone(),
            ..self.clone()
        }
    }
}

fn write_key(path: &Path, pem: &str) {
    std::fs::write(path, pem).expect("key file");
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o600)).expect("chmod 600");
}

impl Ca {
    /// A fresh CA named `name`, its files in `dir`.
    pub fn new(dir: &Path, name: &str) -> Self {
        let key = KeyPair::generate().expect("CA key");
        let mut params = CertificateParams::new(Vec::<String>::new()).expect("params");
        params.is_ca = IsCa::Ca(BasicConstraints::Unconstrained);
        params.key_usages = vec![KeyUsagePurpose::KeyCertSign, KeyUsagePurpose::CrlSign];
        params
            .distinguished_name
            .push(DnType::CommonName, format!("helirig test CA {name}"));
        let cert = params.self_signed(&key).expect("CA certificate");
        let pem = dir.join(format!("ca-{name}.pem"));
        std::fs::write(&pem, cert.pem()).expect("CA file");
        Self {
            pem,
            issuer: Issuer::new(params, key),
            dir: dir.to_owned(),
        }
    }

    /// A certificate of this CA for `name`: the remote bridge's (`server`: valid for 127.0.0.1
    /// and localhost) or a stand-in's.
    pub fn end(&self, name: &str, server: bool) -> EndFiles {
        let key = KeyPair::generate().expect("key");
        let names = if server {
            vec!["127.0.0.1".to_owned(), "localhost".to_owned()]
        } else {
            Vec::new()
        };
        let mut params = CertificateParams::new(names).expect("params");
        params.distinguished_name.push(DnType::CommonName, name);
        params.extended_key_usages = vec![if server {
            ExtendedKeyUsagePurpose::ServerAuth
        } else {
            ExtendedKeyUsagePurpose::ClientAuth
        }];
        let cert = params.signed_by(&key, &self.issuer).expect("certificate");
        let (cert_path, key_path) = (
            self.dir.join(format!("{name}.pem")),
            self.dir.join(format!("{name}.key")),
        );
        std::fs::write(&cert_path, cert.pem()).expect("certificate file");
        write_key(&key_path, &key.serialize_pem());
        EndFiles {
            ca: self.pem.clone(),
            cert: cert_path,
            key: key_path,
        }
    }
}
