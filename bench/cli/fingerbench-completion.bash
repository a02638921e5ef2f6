# bash completion for fingerbench (installed as share/bash-completion/completions/fingerbench;
# or: source bench/cli/fingerbench-completion.bash). Everything it offers is read from the
# binary itself, so it cannot drift from it: the subcommands from `fingerbench --help`, each
# subcommand's options from `fingerbench SUB --help`, and the names after --scenario, --object,
# --policy, --set and `list` from `fingerbench list ... --names`.

_fingerbench() {
  local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD - 1]}
  local fb=${COMP_WORDS[0]} sub=${COMP_WORDS[1]:-}
  COMPREPLY=()
  if ((COMP_CWORD == 1)); then
    local subs
    subs=$("$fb" --help 2>/dev/null | sed -n '/^subcommands:/,/^$/s/^  \([a-z-]*\) .*/\1/p')
    mapfile -t COMPREPLY < <(compgen -W "$subs --help --version" -- "$cur")
    return
  fi
  case $prev in
    --scenario)
      mapfile -t COMPREPLY < <(compgen -W "$("$fb" list scenarios --names 2>/dev/null)" -- "$cur")
      mapfile -t -O "${#COMPREPLY[@]}" COMPREPLY < <(compgen -f -X '!*.yaml' -- "$cur")
      return ;;
    --object)
      mapfile -t COMPREPLY < <(compgen -W "$("$fb" list objects --names 2>/dev/null)" -- "$cur")
      return ;;
    --policy)
      mapfile -t COMPREPLY < <(compgen -W "$("$fb" list policies --names 2>/dev/null)" -- "$cur")
      return ;;
    --set)
      mapfile -t COMPREPLY < <(compgen -W "$("$fb" list keys --names 2>/dev/null)" -S = -- "$cur")
      compopt -o nospace 2>/dev/null
      return ;;
  esac
  if [ "$sub" = list ] && ((COMP_CWORD == 2)) && [[ $cur != -* ]]; then
    mapfile -t COMPREPLY < <(compgen -W "policies objects scenarios keys" -- "$cur")
    return
  fi
  if [[ $cur == -* ]]; then
    local options
    options=$("$fb" "$sub" --help 2>/dev/null | sed -n 's/^  \(--[a-z0-9-]*\).*/\1/p')
    mapfile -t COMPREPLY < <(compgen -W "$options --help" -- "$cur")
    return
  fi
  mapfile -t COMPREPLY < <(compgen -f -- "$cur")
}
complete -o filenames -F _fingerbench fingerbench
