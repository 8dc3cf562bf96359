// Runs the Khronos glTF validator (npm gltf-validator, pinned in package.json) on one .glb or
// .gltf file and prints its report's counts, then one line per issue:
//
//   errors 0 warnings 0 infos 1 hints 0
//   info UNUSED_OBJECT /meshes/2: This object may be unused.
//
// Exit status: 0 when the report has no errors, 1 when it has, 2 when the file cannot be read
// or the validator refuses it outright (not glTF at all). The tests of `jettison view`
// (tests/output/test_gltf.c) read the first line; docs/gltf.md says how to run it by hand:
//
//   npm ci --prefix tools/gltf-validator && node tools/gltf-validator/validate.mjs state.glb
import { readFile } from 'node:fs/promises';
import validator from 'gltf-validator';

const SEVERITY = ['error', 'warning', 'info', 'hint'];

async function main(argv) {
    if (argv.length !== 1 || argv[0].startsWith('-')) {
        console.error('usage: node validate.mjs FILE.glb');
        return 2;
    }
    let bytes;
    try {
        bytes = new Uint8Array(await readFile(argv[0]));
    } catch (e) {
        console.error(`${argv[0]}: ${e.message}`);
        return 2;
    }
    // maxIssues 0 means no limit: a count cut short would hide errors behind warnings
    const report = await validator.validateBytes(bytes, { uri: argv[0], maxIssues: 0 });
    const is = report.issues;
    console.log(`errors ${is.numErrors} warnings ${is.numWarnings} infos ${is.numInfos} ` +
                `hints ${is.numHints}`);
    for (const m of is.messages) {
        console.log(`${SEVERITY[m.severity] ?? m.severity} ${m.code} ${m.pointer ?? ''}: ` +
                    `${m.message}`);
    }
    return is.numErrors > 0 ? 1 : 0;
}

main(process.argv.slice(2)).then(
    (code) => { process.exitCode = code; },
    (e) => { console.error(`${process.argv[2]}: the validator refused the file: ${e}`);
             process.exitCode = 2; });
