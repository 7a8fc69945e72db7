# One library per pipeline stage; each folder's CMakeLists.txt builds that
# folder's sources and nothing else. Listed so that a library comes after
# every library it links:
#
#   diagnostics                  SourceFile, DiagnosticList, the one printer
#   io                           files read whole, written atomically
#   resources                    where the shipped schema and model are (include/nlbtc/resources.hpp)
#   grammar  -> diagnostics      LF scanner/parser, typed AST; also nlbtc_lf_tokens (the LF's token spellings)
#   schema   -> diagnostics
#   sema     -> schema           validation, placeholder binding
#   codegen  -> schema           XML, AST dump, canonical LF, dot
#   dataset  -> diagnostics      utterance<TAB>LF corpora, corrections
#   gen      -> dataset, lf_tokens                the construct generator
#   text     -> diagnostics, lf_tokens            normalisation, value extraction (values: include/nlbtc/value.hpp)
#   nn       -> io               the seq2seq model
#   frontend -> nn, text, grammar, sema, schema
#   compiler -> frontend, grammar, sema, codegen, nn, io, resources  (include/nlbtc/compiler.hpp)
#   eval     -> grammar, sema, codegen, dataset, schema     scoring; the compiler under test is passed in
#   server   -> compiler         `nlbtc serve`: HTTP API and the web page (include/nlbtc/server.hpp)
#   speech   -> schema           speech LM generator (nlbtc_speech_model), WAV + PocketSphinx (nlbtc_speech)
#   cli      -> compiler, server, speech, eval and every stage its subcommands drive
foreach(stage diagnostics io resources grammar schema sema codegen dataset gen text nn frontend compiler eval server speech cli)
  add_subdirectory(${stage})
endforeach()
