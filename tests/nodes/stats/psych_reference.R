# Reference values from R for stats_tests. Usage: Rscript psych_reference.R TASK CSV [ARGS]
# psych::ICC and psych::alpha (Revelle), lm() for regression, nortest::lillie.test for the
# Lilliefors test. Prints "key value" lines with 17 significant digits.
suppressMessages(library(psych))
args <- commandArgs(trailingOnly = TRUE)
task <- args[1]
data <- read.csv(args[2], na.strings = "NA", check.names = FALSE)
extra <- args[-(1:2)]
put <- function(key, value) cat(key, formatC(value, digits = 17, format = "g"), "\n")

if (task == "icc") {
  # lmer = FALSE: the classical ANOVA mean squares of Shrout & Fleiss, no lme4 needed.
  res <- ICC(as.matrix(data), lmer = FALSE, alpha = 0.05)$results
  for (i in seq_len(nrow(res))) {
    tag <- res$type[i]
    put(paste0(tag, "_icc"), res$ICC[i]); put(paste0(tag, "_F"), res$F[i])
    put(paste0(tag, "_df1"), res$df1[i]); put(paste0(tag, "_df2"), res$df2[i])
    put(paste0(tag, "_p"), res$p[i])
    put(paste0(tag, "_lower"), res[["lower bound"]][i])
    put(paste0(tag, "_upper"), res[["upper bound"]][i])
  }
} else if (task == "alpha") {
  a <- suppressWarnings(psych::alpha(as.data.frame(data), warnings = FALSE))
  put("raw_alpha", a$total$raw_alpha); put("std_alpha", a$total$std.alpha)
  put("average_r", a$total$average_r)
} else if (task == "lm") {
  f <- as.formula(paste0("`", extra[1], "` ~ ", paste0("`", extra[-1], "`", collapse = " + ")))
  s <- summary(lm(f, data = data))
  co <- s$coefficients
  for (i in seq_len(nrow(co))) {
    put(paste0("estimate_", i - 1), co[i, 1]); put(paste0("se_", i - 1), co[i, 2])
    put(paste0("t_", i - 1), co[i, 3]); put(paste0("p_", i - 1), co[i, 4])
  }
  ci <- confint(lm(f, data = data))
  for (i in seq_len(nrow(ci))) { put(paste0("ci_lower_", i - 1), ci[i, 1]); put(paste0("ci_upper_", i - 1), ci[i, 2]) }
  put("r_squared", s$r.squared); put("adj_r_squared", s$adj.r.squared)
  put("sigma", s$sigma)
  put("F", s$fstatistic[1]); put("df1", s$fstatistic[2]); put("df2", s$fstatistic[3])
  put("F_p", pf(s$fstatistic[1], s$fstatistic[2], s$fstatistic[3], lower.tail = FALSE))
} else if (task == "lillie") {
  suppressMessages(library(nortest))
  r <- lillie.test(data[[extra[1]]])
  put("d", r$statistic); put("p", r$p.value)
} else if (task == "distributions") {
  for (i in seq_len(nrow(data))) {
    r <- data[i, ]
    put(paste0("t_ppf_", i - 1), qt(r$prob, r$df1))
    put(paste0("f_ppf_", i - 1), qf(r$prob, r$df1, r$df2))
    put(paste0("t_sf_", i - 1), pt(r$x, r$df1, lower.tail = FALSE))
    put(paste0("f_sf_", i - 1), pf(abs(r$x), r$df1, r$df2, lower.tail = FALSE))
  }
} else {
  stop("unknown task ", task)
}
