# One library per pipeline stage; each folder's CMakeLists.txt builds that
# folder's sources and nothing else. Listed so that a library comes after
# every library it links:
#
#   diagnostics                  SourceFile, DiagnosticList, the one printer
#   io                           files read whole, written atomically
#   grammar  -> diagnostics      LF scanner/parser, typed AST
#   schema   -> diagnostics
#   sema     -> schema           validation, placeholder binding
#   codegen  -> schema           XML, AST dump, canonical LF, dot
#   dataset  -> diagnostics      utterance<TAB>LF corpora, corrections
#   gen      -> dataset          the construct generator
#   text     -> diagnostics      normalisation, value extraction (values: include/nlbtc/value.hpp)
#   nn       -> io               the seq2seq model
#   frontend -> nn, text, grammar, sema, schema
#   eval     -> schema, grammar, sema, codegen, dataset   scoring (`nlbtc score`)
#   compiler -> frontend, grammar, sema, codegen, nn, io   (include/nlbtc/compiler.hpp)
#   cli      -> compiler and every stage its subcommands drive
foreach(stage diagnostics io grammar schema sema codegen dataset gen text nn frontend eval compiler cli)
  add_subdirectory(${stage})
endforeach()
